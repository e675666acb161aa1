// Controller commands into autopilot setpoints, and telemetry into the HAL (issue 6, item 2).
#include "swarmsweep/autopilot/setpoint.hpp"
#include "swarmsweep/autopilot/telemetry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace swarmsweep::autopilot {
namespace {

protocol::Command command(double vx, double vy, double yaw_rate, double altitude) {
  protocol::Command c;
  c.body_vx = vx;
  c.body_vy = vy;
  c.yaw_rate = yaw_rate;
  c.altitude = altitude;
  return c;
}

TEST(Setpoint, BodyFlightFrameBecomesBodyNedWithAltitudeThroughVz) {
  SetpointLimits limits;
  const auto sp = velocity_setpoint(command(1.0, 0.25, 0.5, 1.5), 1.3, limits);
  EXPECT_FALSE(sp.was_invalid);
  EXPECT_FALSE(sp.was_clamped);
  EXPECT_EQ(sp.message.coordinate_frame, mavlink::frame::kBodyNed);
  EXPECT_EQ(sp.message.type_mask, mavlink::kMaskVelocityAndYawRate);
  EXPECT_FLOAT_EQ(sp.message.vx, 1.0f);
  EXPECT_FLOAT_EQ(sp.message.vy, -0.25f);      // left in the HAL, right in MAVLink
  EXPECT_FLOAT_EQ(sp.message.yaw_rate, -0.5f);  // counter-clockwise in the HAL, clockwise in MAVLink
  EXPECT_NEAR(sp.message.vz, -0.2f, 1e-6);      // 0.2 m low: climb (negative down)
}

TEST(Setpoint, EveryValueIsClampedToTheLimits) {
  SetpointLimits limits;
  limits.max_speed_m_s = 1.0;
  limits.max_climb_m_s = 0.5;
  limits.max_yaw_rate_deg_s = 45;
  limits.max_altitude_m = 3;
  const auto sp = velocity_setpoint(command(3.0, 4.0, 10.0, 50.0), 1.0, limits);
  EXPECT_TRUE(sp.was_clamped);
  EXPECT_NEAR(std::hypot(sp.message.vx, sp.message.vy), 1.0, 1e-6);
  EXPECT_NEAR(sp.message.vx, 0.6, 1e-6);  // direction kept
  EXPECT_NEAR(sp.message.yaw_rate, -std::numbers::pi / 4, 1e-6);
  EXPECT_NEAR(sp.message.vz, -0.5, 1e-6);  // climb limited (towards 3 m, not 50)
  const auto low = velocity_setpoint(command(0, 0, 0, -5.0), 0.5, limits);
  EXPECT_TRUE(low.was_clamped);
  EXPECT_NEAR(low.message.vz, 0.0, 1e-6);  // held at the 0.5 m floor, not driven into the ground
}

TEST(Setpoint, ANonFiniteCommandBecomesAHover) {
  SetpointLimits limits;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& c : {command(nan, 0, 0, 1.5), command(0, inf, 0, 1.5), command(0, 0, -inf, 1.5), command(1, 0, 0, nan)}) {
    const auto sp = velocity_setpoint(c, 1.5, limits);
    EXPECT_TRUE(sp.was_invalid);
    EXPECT_EQ(sp.message.vx, 0.0f);
    EXPECT_EQ(sp.message.vy, 0.0f);
    EXPECT_EQ(sp.message.yaw_rate, 0.0f);
    EXPECT_NEAR(sp.message.vz, 0.0f, 1e-6);  // holds the current altitude
    EXPECT_TRUE(std::isfinite(sp.message.vz));
  }
  const auto no_altitude = velocity_setpoint(command(1, 0, 0, 1.5), nan, limits);
  EXPECT_TRUE(no_altitude.was_invalid);
  EXPECT_EQ(no_altitude.message.vz, 0.0f);
}

TEST(Telemetry, NedVelocityAndClockwiseYawBecomeTheHalsBodyFrame) {
  Telemetry t;
  const auto now = SteadyClock::now();
  mavlink::Frame hb;
  hb.sysid = 1;
  hb.compid = 1;
  hb.msgid = mavlink::Heartbeat::kId;
  mavlink::Heartbeat beat;
  beat.autopilot = 12;
  beat.base_mode = 0x81;
  hb.payload = mavlink::pack(beat);
  ASSERT_TRUE(t.take(hb, now));
  EXPECT_TRUE(t.armed());
  const auto feed = [&](const auto& m) {
    mavlink::Frame f;
    f.sysid = 1;
    f.compid = 1;
    f.msgid = std::decay_t<decltype(m)>::kId;
    f.payload = mavlink::pack(m);
    t.take(f, now);
  };
  mavlink::Attitude att;
  att.yaw = static_cast<float>(std::numbers::pi / 2);  // facing east
  att.yawspeed = 0.1f;
  feed(att);
  mavlink::LocalPositionNed lp;
  lp.vx = 0.0f;  // north
  lp.vy = 2.0f;  // east: straight ahead
  lp.vz = -0.5f;  // climbing
  lp.z = -1.2f;
  feed(lp);
  auto s = flight_state(t, now, 0.5);
  EXPECT_NEAR(s.body_velocity.x(), 2.0, 1e-6);
  EXPECT_NEAR(s.body_velocity.y(), 0.0, 1e-6);
  EXPECT_NEAR(s.body_velocity.z(), 0.5, 1e-6);
  EXPECT_NEAR(s.yaw, -std::numbers::pi / 2, 1e-6);
  EXPECT_NEAR(s.yaw_rate, -0.1, 1e-6);
  EXPECT_NEAR(s.altitude, 1.2, 1e-6);  // only the local position gives an altitude so far

  mavlink::DistanceSensor down;
  down.orientation = 25;
  down.current_distance = 148;
  feed(down);
  EXPECT_NEAR(flight_state(t, now, 0.5).altitude, 1.48, 1e-9);  // the rangefinder wins
  mavlink::DistanceSensor forward;
  forward.orientation = 0;
  forward.current_distance = 900;
  feed(forward);
  EXPECT_NEAR(flight_state(t, now, 0.5).altitude, 1.48, 1e-9);  // a forward rangefinder is not altitude
  EXPECT_FALSE(altitude_above_ground(t, now + std::chrono::seconds(2), 0.5).has_value());  // all stale

  Telemetry u = t;
  u.distance = {};
  mavlink::DistanceSensor nothing_in_range;
  nothing_in_range.orientation = 25;
  nothing_in_range.min_distance = 10;
  nothing_in_range.max_distance = 4000;
  nothing_in_range.current_distance = 4000;  // at its maximum: nothing seen
  mavlink::Frame f;
  f.sysid = 1;
  f.compid = 1;
  f.msgid = mavlink::DistanceSensor::kId;
  f.payload = mavlink::pack(nothing_in_range);
  u.take(f, now);
  EXPECT_NEAR(flight_state(u, now, 0.5).altitude, 1.2, 1e-6);  // an out-of-range reading is no altitude
}

TEST(Telemetry, AGroundStationsHeartbeatIsNotTheAutopilot) {
  Telemetry t;
  mavlink::Frame hb;
  hb.sysid = 255;
  hb.msgid = mavlink::Heartbeat::kId;
  mavlink::Heartbeat gcs;
  gcs.autopilot = 8;  // MAV_AUTOPILOT_INVALID
  hb.payload = mavlink::pack(gcs);
  EXPECT_FALSE(t.take(hb, SteadyClock::now()));
  EXPECT_FALSE(t.heartbeat.at.has_value());
}

}  // namespace
}  // namespace swarmsweep::autopilot
