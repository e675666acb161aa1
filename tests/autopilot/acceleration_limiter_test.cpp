// The horizontal setpoint ramp (AccelerationLimiter).
#include "swarmsweep/autopilot/setpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmsweep::autopilot {
namespace {

Setpoint target(double vx, double vy) {
  Setpoint sp = still_setpoint();
  sp.message.vx = static_cast<float>(vx);
  sp.message.vy = static_cast<float>(vy);
  return sp;
}

Setpoint ramped(AccelerationLimiter& ramp, double vx, double vy, double dt) {
  Setpoint sp = target(vx, vy);
  ramp.apply(sp, dt);
  return sp;
}

TEST(AccelerationLimiter, AStepToOneMetrePerSecondTakesOneSecondAtOneMetrePerSecondSquared) {
  AccelerationLimiter ramp(1.0);
  double previous = 0;
  for (int tick = 1; tick <= 10; ++tick) {
    const double vx = ramped(ramp, 1.0, 0, 0.1).message.vx;
    EXPECT_LE(vx, 1.0) << "tick " << tick;
    EXPECT_NEAR(vx - previous, 0.1, 1e-6) << "tick " << tick;
    if (tick < 10) {
      EXPECT_LT(vx, 0.95) << "reached early, at tick " << tick;
    }
    previous = vx;
  }
  EXPECT_NEAR(previous, 1.0, 1e-6);
  for (int tick = 0; tick < 5; ++tick) EXPECT_NEAR(ramped(ramp, 1.0, 0, 0.1).message.vx, 1.0, 1e-6) << "overshoot";
}

TEST(AccelerationLimiter, TheRateIsMaxAccel) {
  AccelerationLimiter ramp(2.5);
  EXPECT_NEAR(ramped(ramp, 1.0, 0, 0.1).message.vx, 0.25, 1e-6);
  EXPECT_NEAR(ramped(ramp, 1.0, 0, 0.2).message.vx, 0.75, 1e-6);
  EXPECT_NEAR(ramped(ramp, 1.0, 0, 0.2).message.vx, 1.0, 1e-6);  // 1.25 would overshoot
}

TEST(AccelerationLimiter, SlowingDownIsRampedToo) {
  AccelerationLimiter ramp(1.0);
  for (int tick = 0; tick < 10; ++tick) ramped(ramp, 1.0, 0, 0.1);
  EXPECT_NEAR(ramped(ramp, 0, 0, 0.1).message.vx, 0.9, 1e-6);
  EXPECT_NEAR(ramped(ramp, -1.0, 0, 0.1).message.vx, 0.8, 1e-6);
}

TEST(AccelerationLimiter, ADirectionChangeIsRampedAsAVector) {
  AccelerationLimiter ramp(1.0);
  for (int tick = 0; tick < 10; ++tick) ramped(ramp, 1.0, 0, 0.1);
  // From (1, 0) to (0, 1): the change of 1.41 m/s goes straight there, 0.1 m/s per tick.
  const auto first = ramped(ramp, 0, 1.0, 0.1).message;
  EXPECT_NEAR(first.vx, 1.0 - 0.1 / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(first.vy, 0.1 / std::sqrt(2.0), 1e-6);
  double vx = first.vx, vy = first.vy;
  int ticks = 1;
  while (std::hypot(vx - 0, vy - 1) > 1e-6 && ticks < 100) {
    const auto m = ramped(ramp, 0, 1.0, 0.1).message;
    EXPECT_LE(std::hypot(m.vx - vx, m.vy - vy), 0.1 + 1e-6);
    EXPECT_NEAR(m.vx + m.vy, 1.0, 1e-5) << "off the straight line";
    vx = m.vx;
    vy = m.vy;
    ++ticks;
  }
  EXPECT_EQ(ticks, 15);  // ceil(1.414 / 0.1)
}

TEST(AccelerationLimiter, ALongGapCountsAsHalfASecond) {
  AccelerationLimiter ramp(1.0);
  EXPECT_NEAR(ramped(ramp, 2.0, 0, 10.0).message.vx, 0.5, 1e-6);
  EXPECT_NEAR(ramped(ramp, 2.0, 0, 0.5).message.vx, 1.0, 1e-6);
  EXPECT_NEAR(ramped(ramp, 2.0, 0, -1.0).message.vx, 1.0, 1e-6) << "a negative dt moved the setpoint";
  EXPECT_NEAR(ramped(ramp, 2.0, 0, 0).message.vx, 1.0, 1e-6);
}

TEST(AccelerationLimiter, ResetStartsAgainFromRest) {
  AccelerationLimiter ramp(1.0);
  for (int tick = 0; tick < 10; ++tick) ramped(ramp, 1.0, 0, 0.1);
  ramp.reset();
  EXPECT_NEAR(ramped(ramp, 1.0, 0, 0.1).message.vx, 0.1, 1e-6);
  ramp.reset();
  EXPECT_NEAR(ramped(ramp, 0, -1.0, 0.1).message.vy, -0.1, 1e-6);
}

TEST(AccelerationLimiter, OnlyTheHorizontalVelocityIsRamped) {
  AccelerationLimiter ramp(1.0);
  Setpoint sp = target(1.0, 0);
  sp.message.vz = -0.5f;
  sp.message.yaw_rate = 1.2f;
  ramp.apply(sp, 0.1);
  EXPECT_FLOAT_EQ(sp.message.vz, -0.5f);
  EXPECT_FLOAT_EQ(sp.message.yaw_rate, 1.2f);
  EXPECT_EQ(sp.message.type_mask, mavlink::kMaskVelocityAndYawRate);
}

}  // namespace
}  // namespace swarmsweep::autopilot
