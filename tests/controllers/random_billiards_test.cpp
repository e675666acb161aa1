#include "controllers/fake_robot.hpp"
#include "swarmsweep/controllers/random_billiards.hpp"
#include "swarmsweep/hal/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmsweep {
namespace {

using controllers::BilliardsCore;
using controllers::RandomBilliards;
using controllers::RbParams;
using controllers::Reaction;
using hal::deg2rad;
using hal::rad2deg;
using hal::wrap_angle;
using testing::FakeRobot;

// A boundary `distance` m away whose inward normal, in the body frame, points at `normal_deg`.
hal::BoundaryDetection edge(double distance, double normal_deg) {
  return {distance, hal::heading_vector(deg2rad(normal_deg))};
}

TEST(RandomBilliards, FliesStraightAtSamplingSpeedAndAltitudeWithPayloadOn) {
  FakeRobot robot;
  RandomBilliards rb(RbParams{});
  rb.init(robot);
  rb.step();
  EXPECT_DOUBLE_EQ(robot.velocity_cmd.x(), 1.0);
  EXPECT_DOUBLE_EQ(robot.velocity_cmd.y(), 0.0);
  EXPECT_DOUBLE_EQ(robot.yaw_rate_cmd, 0.0);
  EXPECT_DOUBLE_EQ(robot.altitude_cmd, 1.5);
  EXPECT_TRUE(robot.sampling);
}

TEST(RandomBilliards, IgnoresABoundaryFartherThanFiveCentimetres) {
  FakeRobot robot;
  BilliardsCore core(RbParams{});
  core.init(robot, "test");
  robot.edges = {edge(0.06, 180)};  // straight ahead, 6 cm away
  EXPECT_FALSE(core.boundary_reaction().has_value());
}

TEST(RandomBilliards, IgnoresANearBoundaryWhenAlreadyHeadingInward) {
  FakeRobot robot;
  BilliardsCore core(RbParams{});
  core.init(robot, "test");
  robot.edges = {edge(0.01, 20)};  // inward normal almost ahead: we fly away from it
  EXPECT_FALSE(core.boundary_reaction().has_value());
}

// Over many seeded draws and edge orientations: the new heading always points into the arena
// and is never within 5 deg of the reverse heading.
TEST(RandomBilliards, NewHeadingAlwaysInwardAndNeverWithinFiveDegreesOfReverse) {
  FakeRobot robot(42);
  BilliardsCore core(RbParams{});
  core.init(robot, "test");
  double closest_to_reverse = 180;
  for (int i = 0; i < 20000; ++i) {
    const double normal_deg = 91 + (i % 179);  // normals behind us: heading out of the arena
    robot.edges = {edge(0.02, normal_deg)};
    const auto heading = core.boundary_reaction();
    ASSERT_TRUE(heading.has_value());
    const Eigen::Vector2d u = hal::heading_vector(*heading);
    ASSERT_GT(u.dot(robot.edges[0].inward_normal), 0) << "normal " << normal_deg << " heading " << rad2deg(*heading);
    closest_to_reverse = std::min(closest_to_reverse, std::abs(rad2deg(wrap_angle(*heading - M_PI))));
  }
  EXPECT_GE(closest_to_reverse, 5.0);
  EXPECT_LT(closest_to_reverse, 6.0);  // the exclusion is 5 deg, not wider
}

TEST(RandomBilliards, AtACornerTheNewHeadingPointsAwayFromBothEdges) {
  FakeRobot robot(7);
  BilliardsCore core(RbParams{});
  core.init(robot, "test");
  robot.edges = {edge(0.03, 180), edge(0.04, -90)};  // edges ahead and to the left
  for (int i = 0; i < 5000; ++i) {
    const auto heading = core.boundary_reaction();
    ASSERT_TRUE(heading.has_value());
    const Eigen::Vector2d u = hal::heading_vector(*heading);
    ASSERT_GT(u.dot(robot.edges[0].inward_normal), 0);
    ASSERT_GT(u.dot(robot.edges[1].inward_normal), 0);
  }
}

TEST(RandomBilliards, ReactsToABoundaryWhenOutsideTheArena) {
  FakeRobot robot;
  BilliardsCore core(RbParams{});
  core.init(robot, "test");
  robot.edges = {edge(-0.2, 180)};
  EXPECT_EQ(core.step(), Reaction::Boundary);
  EXPECT_TRUE(core.turning());
  EXPECT_DOUBLE_EQ(robot.velocity_cmd.x(), 0.0);  // turns on the spot
}

struct ObstacleCase {
  Eigen::Vector3d position;
  double min_deg, max_deg;  // expected turn magnitude range
  double sign;              // -1 clockwise, +1 counter-clockwise
};

void expect_turns(const ObstacleCase& c) {
  FakeRobot robot(3);
  BilliardsCore core(RbParams{});
  core.init(robot, "test");
  robot.obstacle_list = {c.position};
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 4000; ++i) {
    const auto turn = core.obstacle_reaction();
    ASSERT_TRUE(turn.has_value());
    ASSERT_EQ(std::copysign(1.0, *turn), c.sign);
    lo = std::min(lo, std::abs(rad2deg(*turn)));
    hi = std::max(hi, std::abs(rad2deg(*turn)));
  }
  EXPECT_GE(lo, c.min_deg);
  EXPECT_LE(hi, c.max_deg);
  EXPECT_LT(lo, c.min_deg + 1);  // the whole range is used
  EXPECT_GT(hi, c.max_deg - 1);
}

TEST(RandomBilliards, ShortRangeObstacleOnTheLeftTurnsClockwiseTenToThirtyDegrees) {
  expect_turns({{0.8, 0.3, 0}, 10, 30, -1});
}

TEST(RandomBilliards, ShortRangeObstacleOnTheRightTurnsCounterClockwise) {
  expect_turns({{0.7, -0.5, 0}, 10, 30, +1});  // bearing -35.5 deg: inside the 90 deg cone
}

TEST(RandomBilliards, MediumRangeObstacleTurnsFiveToSeventyDegrees) {
  expect_turns({{2.0, 0.5, 0}, 5, 70, -1});  // 2.06 m, bearing 14 deg
}

TEST(RandomBilliards, ShortRangeBandHasPriorityOverMediumRange) {
  FakeRobot robot(5);
  BilliardsCore core(RbParams{});
  core.init(robot, "test");
  robot.obstacle_list = {{2.0, -0.2, 0}, {0.9, 0.1, 0}};  // medium on the right, short on the left
  for (int i = 0; i < 1000; ++i) {
    const double turn = rad2deg(*core.obstacle_reaction());
    ASSERT_LT(turn, 0);  // follows the short-range obstacle: clockwise
    ASSERT_GE(-turn, 10);
    ASSERT_LE(-turn, 30);
  }
}

TEST(RandomBilliards, IgnoresObstaclesOutsideTheirCones) {
  FakeRobot robot;
  BilliardsCore core(RbParams{});
  core.init(robot, "test");
  // 0.9 m at bearing 50 deg (outside the 90 deg short cone, and the 60 deg medium cone);
  // 2.0 m at bearing 35 deg (outside the medium cone); 2.6 m straight ahead (out of range).
  robot.obstacle_list = {{0.9 * std::cos(deg2rad(50)), 0.9 * std::sin(deg2rad(50)), 0},
                         {2.0 * std::cos(deg2rad(35)), 2.0 * std::sin(deg2rad(35)), 0},
                         {2.6, 0, 0}};
  EXPECT_FALSE(core.obstacle_reaction().has_value());
}

TEST(RandomBilliards, CompletesATurnThenResumesStraightFlight) {
  FakeRobot robot(11);
  BilliardsCore core(RbParams{});
  core.init(robot, "test");
  robot.flight_state.yaw = 0.3;
  core.turn_by(deg2rad(45));
  int steps = 0;
  while (core.turning() && steps < 100) {
    robot.advance_yaw();
    core.step();
    ++steps;
  }
  EXPECT_NEAR(rad2deg(wrap_angle(robot.flight_state.yaw - 0.3)), 45, 0.5);
  EXPECT_LE(steps, 6);  // 45 deg at 90 deg/s and 10 Hz: five steps, then straight on
  EXPECT_DOUBLE_EQ(robot.velocity_cmd.x(), 1.0);
}

TEST(RandomBilliards, RefusesToStartWithoutAnObstacleSensor) {
  FakeRobot robot;
  robot.has_obstacle_sensor = false;
  RandomBilliards rb(RbParams{});
  EXPECT_THROW(rb.init(robot), hal::MissingDevice);
}

}  // namespace
}  // namespace swarmsweep
