// HilFrame: a real vehicle's autopilot local frame (NED, yaw clockwise from north) mapped onto the
// arena frame (x, y, yaw counter-clockwise from +x) through its start pose and its pose at arming.
#include "swarmsweep/hal/geometry.hpp"
#include "swarmsweep/world/hil_frame.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace swarmsweep::world {
namespace {

constexpr double kTol = 1e-9;

TEST(HilFrame, TheArmingPoseIsTheStartPose) {
  const HilFrame f({3, -4, hal::deg2rad(90)}, {12.5, -7.25, 0.3});
  const auto p = f.position(12.5, -7.25);
  EXPECT_NEAR(p.x(), 3, kTol);
  EXPECT_NEAR(p.y(), -4, kTol);
  EXPECT_NEAR(f.heading(0.3), hal::deg2rad(90), kTol);
}

TEST(HilFrame, FlyingForwardMovesAlongTheStartHeading) {
  // Armed facing east in NED (yaw 90 deg), standing in the arena facing +y (90 deg ccw).
  const HilFrame f({0, 0, hal::deg2rad(90)}, {0, 0, hal::deg2rad(90)});
  const auto forward = f.position(0, 2);  // 2 m east = 2 m forward
  EXPECT_NEAR(forward.x(), 0, kTol);
  EXPECT_NEAR(forward.y(), 2, kTol);
  const auto right = f.position(-1, 0);  // 1 m south = 1 m to its right = arena +x when facing +y
  EXPECT_NEAR(right.x(), 1, kTol);
  EXPECT_NEAR(right.y(), 0, kTol);
}

TEST(HilFrame, ClockwiseYawIsACounterClockwiseTurnTheOtherWay) {
  const HilFrame f({0, 0, 0}, {0, 0, 0});
  // North faces +x here; a yaw of +30 deg (clockwise, towards east) turns the heading to -30 deg.
  EXPECT_NEAR(f.heading(hal::deg2rad(30)), hal::deg2rad(-30), kTol);
  const auto east = f.position(0, 1);
  EXPECT_NEAR(east.x(), 0, kTol);
  EXPECT_NEAR(east.y(), -1, kTol);
}

TEST(HilFrame, VelocityTurnsLikePosition) {
  const HilFrame f({5, 5, hal::deg2rad(-45)}, {1, 2, hal::deg2rad(200)});
  const auto a = f.position(1, 2), b = f.position(1.3, 2.4);
  const auto v = f.velocity(0.3, 0.4);
  EXPECT_NEAR(v.x(), b.x() - a.x(), kTol);
  EXPECT_NEAR(v.y(), b.y() - a.y(), kTol);
  EXPECT_NEAR(v.norm(), 0.5, kTol);
}

TEST(HilFrame, AnyHeadingFliesWhereItPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), coord(-50, 50);
  for (int k = 0; k < 200; ++k) {
    const HilFrame f({coord(rng), coord(rng), angle(rng)}, {coord(rng), coord(rng), angle(rng)});
    const double yaw = angle(rng);
    const double n = coord(rng), e = coord(rng);
    // One metre along the vehicle's nose in NED ...
    const auto a = f.position(n, e), b = f.position(n + std::cos(yaw), e + std::sin(yaw));
    // ... is one metre along its arena heading.
    const double h = f.heading(yaw);
    EXPECT_NEAR(b.x() - a.x(), std::cos(h), 1e-9);
    EXPECT_NEAR(b.y() - a.y(), std::sin(h), 1e-9);
    EXPECT_GT(h, -M_PI - 1e-12);
    EXPECT_LE(h, M_PI + 1e-12);
  }
}

TEST(DistanceOutside, ZeroInsideAndBeyondTheNearestEdgeOutside) {
  const auto arena = Arena::square(12);
  EXPECT_EQ(distance_outside(arena, {0, 0}), 0);
  EXPECT_EQ(distance_outside(arena, {5.9, -5.9}), 0);
  EXPECT_NEAR(distance_outside(arena, {7.5, 0}), 1.5, kTol);
  EXPECT_NEAR(distance_outside(arena, {0, -6.25}), 0.25, kTol);
  EXPECT_NEAR(distance_outside(arena, {8, 9}), 3, kTol);  // beyond the corner: the larger of the two
}

}  // namespace
}  // namespace swarmsweep::world
