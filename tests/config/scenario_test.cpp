#include "swarmsweep/config/scenario.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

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
    EXPECT_STREQ(e.what(), "config: no such file: '/nonexistent/scenario.yaml'");
  }
}

TEST(Scenario, ARepeatedKeyIsRefusedNotIgnored) {
  EXPECT_EQ(error_of("agents: 25\nagents: 3\n"), "config: duplicate key 'agents'");
  EXPECT_EQ(error_of("world:\n  cell_m: 1\n  cell_m: -1\n"), "config: duplicate key 'world.cell_m'");
}

TEST(Scenario, InfinityAndNanAreRefusedWithTheirKey) {
  EXPECT_EQ(error_of("world:\n  max_time_s: .inf\n"), "config: world.max_time_s: expected a finite number, got '.inf'");
  EXPECT_EQ(error_of("world:\n  start:\n    heading_min_deg: .nan\n"),
            "config: world.start.heading_min_deg: expected a finite number, got '.nan'");
  EXPECT_EQ(error_of("world:\n  camera:\n    noise_m: .inf\n"), "config: world.camera.noise_m: expected a finite number, got '.inf'");
  EXPECT_EQ(error_of("world:\n  arena:\n    polygon: [[0,0],[10,0],[.nan,10]]\n"),
            "config: world.arena.polygon: vertex coordinates must be finite numbers");
}

TEST(Scenario, AStarPolygonIsRefusedThoughEveryTurnIsLeft) {
  // A pentagram: its five turns are all counter-clockwise, and they add up to 4 pi.
  EXPECT_EQ(error_of("world:\n  arena:\n    polygon: [[20,0],[-16.2,11.8],[6.2,-19],[6.2,19],[-16.2,-11.8]]\n"),
            "config: world.arena.polygon: must be convex: its edges cross each other");
  EXPECT_EQ(error_of("world:\n  arena:\n    polygon: [[-20,-20],[20,-20],[20,20],[-20,20]]\n"), "");
}

TEST(Scenario, SizesBeyondMemoryOrTimeAreRefusedBeforeTheRun) {
  EXPECT_EQ(error_of("world:\n  cell_m: 0.000001\n  region_m: 0.000001\n"),
            "config: world.cell_m: gives 1.6e+15 coverage cells over an arena of 40 x 40 m, more than 100000000");
  EXPECT_EQ(error_of("world:\n  region_m: 0.5\n"), "config: world.region_m: must not be less than world.cell_m");
  EXPECT_EQ(error_of("world:\n  substep_s: 0.000000001\n"),
            "config: world.substep_s: gives 100000000 sub-steps per control step, more than 10000");
  EXPECT_EQ(error_of("world:\n  max_time_s: 1e300\n"),
            "config: world.max_time_s: gives 1e+301 control steps, more than 1000000000");
  EXPECT_EQ(error_of("world:\n  cell_m: 0.01\n  region_m: 1\n"), "");  // 16 million cells
}

TEST(Scenario, ACellWiderThanTheArenaIsRefused) {
  EXPECT_EQ(error_of("world:\n  cell_m: 50\n  region_m: 50\n"),
            "config: world.cell_m: 50 m is wider than the arena (40 x 40 m): one visit would cover it");
  EXPECT_EQ(error_of("world:\n  cell_m: 40\n  region_m: 40\n"), "");
}

TEST(Scenario, StartsAreNamedByAnEdgeOfTheArenaNotByCoordinates) {
  EXPECT_EQ(error_of("world:\n  start:\n    edge: longest\n  sons_start:\n    edge: 3\n"), "");
  EXPECT_EQ(error_of("world:\n  start:\n    edge: southwest\n"),
            "config: world.start.edge: expected south, north, east, west, longest or an edge's index, got 'southwest'");
  EXPECT_EQ(error_of("world:\n  sons_start:\n    edge: 4\n"),
            "config: world.sons_start.edge: the arena has 4 edges (0 to 3), not 4");
  EXPECT_EQ(error_of("world:\n  arena:\n    polygon: [[0, 0], [30, 0], [0, 30]]\n  start:\n    edge: 3\n"),
            "config: world.start.edge: the arena has 3 edges (0 to 2), not 3");
  EXPECT_EQ(error_of("world:\n  start:\n    offset: 1.5\n").rfind("config: world.start.offset: must be within", 0), 0u);
  EXPECT_EQ(error_of("world:\n  sons_start:\n    rw_brain: middle\n"),
            "config: world.sons_start.rw_brain: expected corner or inside, got 'middle'");
  // The old absolute keys are gone: a file that still has them is told so.
  EXPECT_NE(error_of("world:\n  start:\n    area: {x_min: 0, x_max: 1, y_min: 0, y_max: 1}\n").find("world.start.area"),
            std::string::npos);
}

TEST(Scenario, ASonsBrainMustBeOneOfTheAgents) {
  EXPECT_EQ(error_of("approach: sons-bs\nagents: 25\ncontrollers:\n  sons:\n    brain_id: 500\n"),
            "config: controllers.sons.brain_id: 500 is not below agents (25)");
  EXPECT_EQ(error_of("approach: rb\nagents: 25\ncontrollers:\n  sons:\n    brain_id: 500\n"), "");
}

TEST(Scenario, AFifoIsRefusedInsteadOfReadForEver) {
  const auto fifo = std::filesystem::temp_directory_path() / ("scenario_fifo_" + std::to_string(::getpid()));
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    load_scenario(fifo.string());
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "config: '" + fifo.string() + "' is not a regular file");
  }
  std::filesystem::remove(fifo);
}

TEST(Scenario, ShippedPaperConfigLoadsAndEqualsTheDefaults) {
  const auto path = std::filesystem::path(SWARMSWEEP_SOURCE_DIR) / "deploy/configs/paper.yaml";
  const Scenario file = load_scenario(path.string());
  const Scenario defaults;
  EXPECT_EQ(file.agents, defaults.agents);
  EXPECT_DOUBLE_EQ(file.world.uav.max_speed_m_s, defaults.world.uav.max_speed_m_s);
  EXPECT_DOUBLE_EQ(file.world.start.depth_m, defaults.world.start.depth_m);
  EXPECT_EQ(file.world.start.edge, defaults.world.start.edge);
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
  EXPECT_DOUBLE_EQ(file.world.sons_start.inset_m, defaults.world.sons_start.inset_m);
  EXPECT_EQ(file.world.sons_start.rw_brain, defaults.world.sons_start.rw_brain);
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

TEST(Scenario, VehicleTimeoutsRampAndStopHaveTheirDefaults) {
  const VehicleParams v = parse_scenario("").vehicle;
  EXPECT_DOUBLE_EQ(v.connect_timeout_s, 60);
  EXPECT_DOUBLE_EQ(v.ready_timeout_s, 120);
  EXPECT_DOUBLE_EQ(v.mode_timeout_s, 30);
  EXPECT_DOUBLE_EQ(v.arm_timeout_s, 30);
  EXPECT_DOUBLE_EQ(v.takeoff_timeout_s, 30);
  EXPECT_DOUBLE_EQ(v.land_timeout_s, 60);
  EXPECT_DOUBLE_EQ(v.land_command_timeout_s, 5);
  EXPECT_DOUBLE_EQ(v.land_mode_timeout_s, 5);
  EXPECT_DOUBLE_EQ(v.land_descent_timeout_s, 40);
  EXPECT_DOUBLE_EQ(v.max_accel_m_s2, 1.0);
  EXPECT_DOUBLE_EQ(v.command_timeout_s, 1.0);
  EXPECT_EQ(v.on_stop, "land");
}

TEST(Scenario, VehicleStreamRatesHaveTheirDefaults) {
  const VehicleStreams r = parse_scenario("").vehicle.streams;
  EXPECT_DOUBLE_EQ(r.attitude_hz, 50);
  EXPECT_DOUBLE_EQ(r.local_position_hz, 30);
  EXPECT_DOUBLE_EQ(r.distance_sensor_hz, 10);
  EXPECT_DOUBLE_EQ(r.altitude_hz, 10);
  EXPECT_DOUBLE_EQ(r.sys_status_hz, 2);
  EXPECT_DOUBLE_EQ(r.extended_sys_state_hz, 5);
  EXPECT_DOUBLE_EQ(r.ekf_status_hz, 2);
}

TEST(Scenario, VehicleKeysAreRead) {
  const VehicleParams v = parse_scenario(
                              "vehicle:\n  connect_timeout_s: 5\n  ready_timeout_s: 7.5\n  mode_timeout_s: 3\n"
                              "  arm_timeout_s: 4\n  takeoff_timeout_s: 20\n  land_timeout_s: 90\n  max_accel_m_s2: 0.5\n"
                              "  on_stop: hover\n  streams:\n    attitude_hz: 100\n    local_position_hz: 0\n"
                              "    distance_sensor_hz: 0\n    altitude_hz: 1\n    sys_status_hz: 0.5\n"
                              "    extended_sys_state_hz: 4\n    ekf_status_hz: 0\n")
                              .vehicle;
  EXPECT_DOUBLE_EQ(v.connect_timeout_s, 5);
  EXPECT_DOUBLE_EQ(v.ready_timeout_s, 7.5);
  EXPECT_DOUBLE_EQ(v.mode_timeout_s, 3);
  EXPECT_DOUBLE_EQ(v.arm_timeout_s, 4);
  EXPECT_DOUBLE_EQ(v.takeoff_timeout_s, 20);
  EXPECT_DOUBLE_EQ(v.land_timeout_s, 90);
  EXPECT_DOUBLE_EQ(v.max_accel_m_s2, 0.5);
  EXPECT_EQ(v.on_stop, "hover");
  EXPECT_DOUBLE_EQ(v.streams.attitude_hz, 100);
  EXPECT_DOUBLE_EQ(v.streams.local_position_hz, 0);  // 0: not asked for
  EXPECT_DOUBLE_EQ(v.streams.distance_sensor_hz, 0);
  EXPECT_DOUBLE_EQ(v.streams.altitude_hz, 1);
  EXPECT_DOUBLE_EQ(v.streams.sys_status_hz, 0.5);
  EXPECT_DOUBLE_EQ(v.streams.extended_sys_state_hz, 4);
  EXPECT_DOUBLE_EQ(v.streams.ekf_status_hz, 0);
}

TEST(Scenario, LandingStageTimeoutsAreReadAndBoundedByTheWholeLanding) {
  const VehicleParams v = parse_scenario("vehicle:\n  land_command_timeout_s: 2\n  land_mode_timeout_s: 3.5\n"
                                         "  land_descent_timeout_s: 30\n  land_timeout_s: 35.5\n")
                              .vehicle;
  EXPECT_DOUBLE_EQ(v.land_command_timeout_s, 2);
  EXPECT_DOUBLE_EQ(v.land_mode_timeout_s, 3.5);
  EXPECT_DOUBLE_EQ(v.land_descent_timeout_s, 30);
  EXPECT_DOUBLE_EQ(v.land_timeout_s, 35.5);
  EXPECT_EQ(error_of("vehicle:\n  land_descent_timeout_s: 55\n"),
            "config: vehicle.land_timeout_s: must be at least land_command_timeout_s + land_mode_timeout_s + "
            "land_descent_timeout_s (65 s)");
}

TEST(Scenario, OnStopIsLandOrHover) {
  EXPECT_EQ(error_of("vehicle:\n  on_stop: fly\n"), "config: vehicle.on_stop: expected land or hover, got 'fly'");
}

TEST(Scenario, ANegativeStreamRateIsRefusedWithItsKey) {
  EXPECT_NE(error_of("vehicle:\n  streams:\n    attitude_hz: -1\n").find("config: vehicle.streams.attitude_hz: must not be negative"),
            std::string::npos)
      << error_of("vehicle:\n  streams:\n    attitude_hz: -1\n");
  EXPECT_NE(error_of("vehicle:\n  streams:\n    ekf_status_hz: -0.5\n").find("vehicle.streams.ekf_status_hz"),
            std::string::npos);
  EXPECT_EQ(error_of("vehicle:\n  streams:\n    attitude_hz: fast\n"),
            "config: vehicle.streams.attitude_hz: expected a number, got 'fast'");
}

TEST(Scenario, StreamsIsASectionOfKnownRates) {
  EXPECT_EQ(error_of("vehicle:\n  streams:\n    gps_raw_hz: 5\n"), "config: unknown key 'vehicle.streams.gps_raw_hz'");
  EXPECT_NE(error_of("vehicle:\n  streams: 10\n").find("vehicle.streams: expected a mapping of keys"), std::string::npos);
}

TEST(Scenario, VehicleTimeoutsMustBePositive) {
  for (const char* key : {"connect_timeout_s", "ready_timeout_s", "mode_timeout_s", "arm_timeout_s", "takeoff_timeout_s",
                          "land_timeout_s", "land_command_timeout_s", "land_mode_timeout_s", "land_descent_timeout_s",
                          "max_accel_m_s2"}) {
    for (const char* value : {"0", "-1"}) {
      const std::string e = error_of(std::string("vehicle:\n  ") + key + ": " + value + "\n");
      EXPECT_NE(e.find(std::string("config: vehicle.") + key + ": must be positive"), std::string::npos)
          << key << " = " << value << ": " << e;
    }
  }
}

TEST(Scenario, CommandAttemptsIsNoLongerAKey) {
  EXPECT_EQ(error_of("vehicle:\n  command_attempts: 3\n"), "config: unknown key 'vehicle.command_attempts'");
}

TEST(Scenario, ShippedPaperConfigVehicleEqualsTheDefaults) {
  const auto path = std::filesystem::path(SWARMSWEEP_SOURCE_DIR) / "deploy/configs/paper.yaml";
  const VehicleParams file = load_scenario(path.string()).vehicle;
  const VehicleParams d;
  EXPECT_DOUBLE_EQ(file.connect_timeout_s, d.connect_timeout_s);
  EXPECT_DOUBLE_EQ(file.ready_timeout_s, d.ready_timeout_s);
  EXPECT_DOUBLE_EQ(file.mode_timeout_s, d.mode_timeout_s);
  EXPECT_DOUBLE_EQ(file.arm_timeout_s, d.arm_timeout_s);
  EXPECT_DOUBLE_EQ(file.takeoff_timeout_s, d.takeoff_timeout_s);
  EXPECT_DOUBLE_EQ(file.land_timeout_s, d.land_timeout_s);
  EXPECT_DOUBLE_EQ(file.land_command_timeout_s, d.land_command_timeout_s);
  EXPECT_DOUBLE_EQ(file.land_mode_timeout_s, d.land_mode_timeout_s);
  EXPECT_DOUBLE_EQ(file.land_descent_timeout_s, d.land_descent_timeout_s);
  EXPECT_DOUBLE_EQ(file.max_accel_m_s2, d.max_accel_m_s2);
  EXPECT_EQ(file.on_stop, d.on_stop);
  EXPECT_DOUBLE_EQ(file.streams.attitude_hz, d.streams.attitude_hz);
  EXPECT_DOUBLE_EQ(file.streams.local_position_hz, d.streams.local_position_hz);
  EXPECT_DOUBLE_EQ(file.streams.distance_sensor_hz, d.streams.distance_sensor_hz);
  EXPECT_DOUBLE_EQ(file.streams.altitude_hz, d.streams.altitude_hz);
  EXPECT_DOUBLE_EQ(file.streams.sys_status_hz, d.streams.sys_status_hz);
  EXPECT_DOUBLE_EQ(file.streams.extended_sys_state_hz, d.streams.extended_sys_state_hz);
  EXPECT_DOUBLE_EQ(file.streams.ekf_status_hz, d.streams.ekf_status_hz);
}

// The hil section: which agents are real vehicles, and where each starts in the arena.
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
