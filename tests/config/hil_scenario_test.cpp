// The scenario's hil section: which agents are real vehicles, and where each starts in the arena.
#include "swarmsweep/config/scenario.hpp"

#include <gtest/gtest.h>

namespace swarmsweep::config {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(HilScenario, NoVehiclesByDefault) {
  const auto s = parse_scenario("");
  EXPECT_TRUE(s.hil.vehicles.empty());
  EXPECT_FALSE(s.free_running());
  EXPECT_DOUBLE_EQ(s.hil.leave_margin_m, 1.5);
}

TEST(HilScenario, VehiclesWithAndWithoutPoses) {
  const auto s = parse_scenario(R"(
agents: 5
hil:
  vehicles:
    - {id: 0, x: -2.5, y: -4, heading_deg: 90}
    - {id: 3}
  leave_margin_m: 0.5
)");
  ASSERT_EQ(s.hil.vehicles.size(), 2u);
  EXPECT_TRUE(s.hil.real(0));
  EXPECT_TRUE(s.hil.real(3));
  EXPECT_FALSE(s.hil.real(1));
  EXPECT_DOUBLE_EQ(*s.hil.vehicle(0)->x, -2.5);
  EXPECT_DOUBLE_EQ(*s.hil.vehicle(0)->heading_deg, 90);
  EXPECT_FALSE(s.hil.vehicle(3)->has_pose());
  EXPECT_DOUBLE_EQ(s.hil.leave_margin_m, 0.5);
  EXPECT_TRUE(s.free_running());  // real autopilots fly on the wall clock
}

TEST(HilScenario, BadVehiclesAreNamed) {
  EXPECT_NE(error_of("agents: 4\nhil: {vehicles: [{id: 4}]}").find("agent 4 is not below agents (4)"), std::string::npos);
  EXPECT_NE(error_of("hil: {vehicles: [{id: 1}, {id: 1}]}").find("hil.vehicles[1].id: agent 1 is listed twice"),
            std::string::npos);
  EXPECT_NE(error_of("hil: {vehicles: [{id: 1, x: 2}]}").find("give x, y and heading_deg together"), std::string::npos);
  EXPECT_NE(error_of("hil: {vehicles: [{x: 2, y: 1, heading_deg: 0}]}").find("hil.vehicles[0].id: is required"),
            std::string::npos);
  EXPECT_NE(error_of("hil: {vehicles: [{id: 0, z: 1}]}").find("hil.vehicles[0].z"), std::string::npos);
  EXPECT_NE(error_of("hil: {vehicles: 3}").find("hil.vehicles: expected a list"), std::string::npos);
  EXPECT_NE(error_of("hil: {leave_margin_m: -1}").find("hil.leave_margin_m"), std::string::npos);
}

}  // namespace
}  // namespace swarmsweep::config
