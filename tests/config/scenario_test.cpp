#include "swarmsweep/config/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace swarmsweep::config {
namespace {

// The error message a bad scenario gives (empty if it loads).
std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, DefaultsAreThePapersSetup) {
  const Scenario s = parse_scenario("");
  EXPECT_EQ(s.approach, "rb");
  EXPECT_EQ(s.agents, 25);
  EXPECT_DOUBLE_EQ(s.world.arena_size_m, 40);
  EXPECT_DOUBLE_EQ(s.world.sampling.altitude_m, 1.5);
  EXPECT_DOUBLE_EQ(s.world.radio_max_range_m, 10);
  EXPECT_DOUBLE_EQ(s.controllers.rb.boundary_distance_m, 0.05);
  EXPECT_DOUBLE_EQ(s.controllers.rb.medium_turn_max_deg, 70);
  EXPECT_DOUBLE_EQ(s.controllers.paper_step_s, 0.026);
}

TEST(Scenario, ReadsNestedKeys) {
  const Scenario s = parse_scenario("seed: 7\nworld:\n  uav:\n    max_accel_m_s2: 4.5\ncontrollers:\n  rb:\n    short_range_m: 1.2\n");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_DOUBLE_EQ(s.world.uav.max_accel_m_s2, 4.5);
  EXPECT_DOUBLE_EQ(s.controllers.rb.short_range_m, 1.2);
}

TEST(Scenario, UnknownKeyIsNamedWithItsPath) {
  EXPECT_EQ(error_of("world:\n  uav:\n    max_sped_m_s: 3\n"), "config: unknown key 'world.uav.max_sped_m_s'");
}

TEST(Scenario, WrongTypeIsNamed) {
  EXPECT_EQ(error_of("world:\n  radio:\n    max_range_m: far\n"),
            "config: world.radio.max_range_m: expected a number, got 'far'");
}

TEST(Scenario, NegativeRangeIsRefused) {
  EXPECT_NE(error_of("world:\n  obstacles:\n    range_m: -1\n").find("world.obstacles.range_m: must be positive"),
            std::string::npos);
}

TEST(Scenario, UnknownApproachIsRefused) {
  EXPECT_NE(error_of("approach: spiral\n").find("unknown approach 'spiral'"), std::string::npos);
}

TEST(Scenario, NonConvexPolygonIsRefused) {
  EXPECT_NE(error_of("world:\n  arena:\n    polygon: [[0,0],[10,0],[1,1],[0,10]]\n").find("convex"), std::string::npos);
}

TEST(Scenario, InvalidYamlGivesOneLineWithTheLine) {
  const auto e = error_of("world: [1, 2\n");
  EXPECT_NE(e.find("not valid YAML"), std::string::npos);
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(Scenario, UnreadableFileIsNamed) {
  try {
    load_scenario("/nonexistent/scenario.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "config: cannot read '/nonexistent/scenario.yaml'");
  }
}

TEST(Scenario, ShippedPaperConfigLoadsAndEqualsTheDefaults) {
  const auto path = std::filesystem::path(SWARMSWEEP_SOURCE_DIR) / "deploy/configs/paper.yaml";
  const Scenario file = load_scenario(path.string());
  const Scenario defaults;
  EXPECT_EQ(file.agents, defaults.agents);
  EXPECT_DOUBLE_EQ(file.world.uav.max_speed_m_s, defaults.world.uav.max_speed_m_s);
  EXPECT_DOUBLE_EQ(file.world.start.y_max, defaults.world.start.y_max);
  EXPECT_DOUBLE_EQ(file.controllers.rb.short_turn_min_deg, defaults.controllers.rb.short_turn_min_deg);
  EXPECT_DOUBLE_EQ(file.lockstep.deadline_s, defaults.lockstep.deadline_s);
  EXPECT_EQ(file.world.radio_sender_position.has_value(), defaults.world.radio_sender_position.has_value());
  EXPECT_DOUBLE_EQ(file.world.pheromone_deposit, defaults.world.pheromone_deposit);
  EXPECT_EQ(file.controllers.ldr_random.density_threshold, defaults.controllers.ldr_random.density_threshold);
  EXPECT_DOUBLE_EQ(file.controllers.ldr_repulsive.inhibit_after_boundary_paper_steps,
                   defaults.controllers.ldr_repulsive.inhibit_after_boundary_paper_steps);
  EXPECT_DOUBLE_EQ(file.controllers.pm.inhibit_after_pheromone_paper_steps,
                   defaults.controllers.pm.inhibit_after_pheromone_paper_steps);
  EXPECT_EQ(file.controllers.sons.brain_id, defaults.controllers.sons.brain_id);
  EXPECT_EQ(file.controllers.sons.formation.supervisors, defaults.controllers.sons.formation.supervisors);
  EXPECT_DOUBLE_EQ(file.controllers.sons.settle_tolerance_m, defaults.controllers.sons.settle_tolerance_m);
  EXPECT_DOUBLE_EQ(file.controllers.sons_rw.overshoot_m, defaults.controllers.sons_rw.overshoot_m);
  EXPECT_DOUBLE_EQ(file.controllers.sons_bs.exit_margin_m, defaults.controllers.sons_bs.exit_margin_m);
  EXPECT_EQ(file.world.sons_start.formed, defaults.world.sons_start.formed);
  EXPECT_DOUBLE_EQ(file.world.sons_start.bs_brain_y, defaults.world.sons_start.bs_brain_y);
}

TEST(Scenario, SenderPositionsAreAutomaticForLdrRepulsiveOnly) {
  Scenario s = parse_scenario("approach: ldr-repulsive\n");
  EXPECT_TRUE(resolved_world(s).radio_sender_position.value());
  s.approach = "rb";
  EXPECT_FALSE(resolved_world(s).radio_sender_position.value());
  EXPECT_TRUE(resolved_world(parse_scenario("world:\n  radio:\n    sender_position: true\n")).radio_sender_position.value());
}

TEST(Scenario, PheromonesAreAutomaticForPmOnlyAndEvaporatePerPaperStep) {
  const WorldParams pm = resolved_world(parse_scenario("approach: pm\n"));
  EXPECT_TRUE(pm.pheromone_enabled.value());
  EXPECT_DOUBLE_EQ(pm.pheromone_evaporation_per_s, 1 / 0.026);
  EXPECT_FALSE(resolved_world(parse_scenario("approach: ldr-random\n")).pheromone_enabled.value());
}

TEST(Scenario, AutoFlagRefusesOtherWords) {
  EXPECT_EQ(error_of("world:\n  pheromone:\n    enabled: maybe\n"),
            "config: world.pheromone.enabled: expected auto, true or false, got 'maybe'");
}

TEST(Scenario, EachMethodHasItsOwnSection) {
  const Scenario s = parse_scenario(
      "controllers:\n  ldr_random:\n    density_threshold: 6\n  ldr_repulsive:\n    inhibit_after_rotation_paper_steps: 100\n"
      "  pm:\n    turn_deg: 30\n");
  EXPECT_EQ(s.controllers.ldr_random.density_threshold, 6);
  EXPECT_EQ(s.controllers.ldr_repulsive.density_threshold, 3);
  EXPECT_DOUBLE_EQ(s.controllers.ldr_repulsive.inhibit_after_notification_paper_steps, 100);
  EXPECT_DOUBLE_EQ(s.controllers.pm.turn_deg, 30);
}

TEST(Scenario, SonsStartKindIsFormedOrScattered) {
  EXPECT_FALSE(parse_scenario("world:\n  sons_start:\n    kind: scattered\n").world.sons_start.formed);
  EXPECT_EQ(error_of("world:\n  sons_start:\n    kind: circle\n"),
            "config: world.sons_start.kind: expected formed or scattered, got 'circle'");
}

TEST(Scenario, SonsSpineNeedsAnOddNumberOfSupervisors) {
  EXPECT_NE(error_of("controllers:\n  sons:\n    supervisors: 4\n").find("controllers.sons.supervisors"), std::string::npos);
}

TEST(Scenario, RepulsiveSectionHasNoRandomTurnKeys) {
  EXPECT_EQ(error_of("controllers:\n  ldr_repulsive:\n    turn_min_deg: 10\n"),
            "config: unknown key 'controllers.ldr_repulsive.turn_min_deg'");
}

}  // namespace
}  // namespace swarmsweep::config
