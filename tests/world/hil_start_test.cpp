// Where a real vehicle starts: its pose in the hil section, or the simulator's own for its id.
#include "swarmsweep/hal/geometry.hpp"
#include "swarmsweep/world/coverage_run.hpp"

#include <gtest/gtest.h>

namespace swarmsweep::world {
namespace {

TEST(HilStart, AVehicleWithoutAPoseStartsWhereTheSimulatorWouldStartIt) {
  config::Scenario s;
  s.agents = 6;
  const auto simulated = start_poses(s);
  s.hil.vehicles.push_back({2, std::nullopt, std::nullopt, std::nullopt});
  const auto p = hil_start_pose(s, 2);
  EXPECT_EQ(p.x, simulated[2].position.x());
  EXPECT_EQ(p.y, simulated[2].position.y());
  EXPECT_EQ(p.heading, simulated[2].yaw);
}

TEST(HilStart, AGivenPoseOverridesOnlyThatVehicle) {
  config::Scenario s;
  s.agents = 6;
  const auto simulated = start_poses(s);
  s.hil.vehicles.push_back({4, -1.5, 2.0, 270.0});
  const auto poses = start_poses(s);
  EXPECT_EQ(poses[4].position.x(), -1.5);
  EXPECT_EQ(poses[4].position.y(), 2.0);
  EXPECT_NEAR(poses[4].yaw, hal::deg2rad(-90), 1e-12);
  EXPECT_EQ(poses[4].position.z(), simulated[4].position.z());
  for (int id : {0, 1, 2, 3, 5}) EXPECT_EQ(poses[static_cast<std::size_t>(id)].position, simulated[static_cast<std::size_t>(id)].position);
  const auto p = hil_start_pose(s, 4);
  EXPECT_EQ(p.x, -1.5);
  EXPECT_EQ(p.y, 2.0);
}

}  // namespace
}  // namespace swarmsweep::world
