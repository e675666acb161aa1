// A real vehicle in the world (World::set_measured): moved where its telemetry puts it, counted by
// the sampling rule on its real altitude and speed, sensed by the simulated UAVs and sensing them.
#include "world/test_util.hpp"

#include <gtest/gtest.h>

namespace swarmsweep::world {
namespace {

using test::uav_at;

config::WorldParams params() {
  config::WorldParams p;
  p.arena_size_m = 20;
  return p;
}

UavState measured(double x, double y, double z, double vx, double vy) {
  auto s = uav_at(x, y, z);
  s.velocity = {vx, vy, 0};
  return s;
}

// One step of the real UAV 0 flown from where it is to `to`, sampling; UAV 1 hovers.
void step_real(World& w, const UavState& to) {
  protocol::Command real_command;
  real_command.sampling = true;
  real_command.body_vx = 3;  // ignored: a real vehicle's setpoint goes to its autopilot, not here
  const auto hover = test::command(0, 1.5, false);
  w.set_measured(0, to);
  w.advance({&real_command, &hover});
}

TEST(HilWorld, ARealUavGoesWhereItsTelemetrySays) {
  World w(params(), 0.1, {uav_at(0, 0, 1.5), uav_at(5, 5, 1.5)}, 1);
  step_real(w, measured(0.1, 0, 1.5, 1.0, 0));
  EXPECT_TRUE(w.is_real(0));
  EXPECT_FALSE(w.is_real(1));
  EXPECT_DOUBLE_EQ(w.uavs()[0].position.x(), 0.1);
  EXPECT_DOUBLE_EQ(w.uavs()[0].velocity.x(), 1.0);
  // Without new telemetry it stays at the last measured pose.
  const auto hover = test::command(0, 1.5, true);
  w.advance({&hover, &hover});
  EXPECT_DOUBLE_EQ(w.uavs()[0].position.x(), 0.1);
}

TEST(HilWorld, ItsCellsCountAlongItsPathWithinTheSamplingRule) {
  World w(params(), 0.1, {uav_at(0.5, 0.5, 1.5), uav_at(5, 5, 1.5)}, 1);
  const auto before = w.coverage().covered_cells();
  // 1.0 m/s at 1.5 m over 3 m in 30 steps: every cell on the way counts.
  for (int k = 1; k <= 30; ++k) step_real(w, measured(0.5 + 0.1 * k, 0.5, 1.5, 1.0, 0));
  EXPECT_GE(w.coverage().covered_cells() - before, 3u);
}

TEST(HilWorld, TooHighOrTooFastCountsNothing) {
  for (const auto& [z, v] : std::vector<std::pair<double, double>>{{1.65, 1.0}, {1.35, 1.0}, {1.5, 1.2}}) {
    World w(params(), 0.1, {uav_at(0.5, 0.5, z), uav_at(5, 5, 1.5)}, 1);
    const auto before = w.coverage().covered_cells();
    for (int k = 1; k <= 30; ++k) step_real(w, measured(0.5 + 0.1 * k * v, 0.5, z, v, 0));
    EXPECT_EQ(w.coverage().covered_cells(), before) << "altitude " << z << " m, speed " << v << " m/s";
  }
}

TEST(HilWorld, WithinTheToleranceItCounts) {
  // The rule's edges: 1.5 +- 0.1 m, and 1 % over 1 m/s.
  World w(params(), 0.1, {uav_at(0.5, 0.5, 1.59), uav_at(5, 5, 1.5)}, 1);
  const auto before = w.coverage().covered_cells();
  for (int k = 1; k <= 30; ++k) step_real(w, measured(0.5 + 0.101 * k, 0.5, 1.59, 1.009, 0));
  EXPECT_GE(w.coverage().covered_cells() - before, 3u);
}

TEST(HilWorld, SimulatedAndRealSenseEachOther) {
  // Real UAV 0 at the origin facing +x, simulated UAV 1 1 m ahead of it.
  World w(params(), 0.1, {uav_at(-3, 0, 1.5), uav_at(1, 0, 1.5, 180)}, 1);
  step_real(w, measured(0, 0, 1.5, 0, 0));
  const auto& sim = w.bundle(1);
  ASSERT_EQ(sim.obstacles.size(), 1u);
  EXPECT_NEAR(sim.obstacles[0].x, 1, 1e-9);  // UAV 1 faces -x: the real one is 1 m ahead of it
  ASSERT_EQ(sim.neighbours.size(), 1u);
  EXPECT_EQ(sim.neighbours[0].id, 0);
  const auto& real = w.bundle(0);
  ASSERT_EQ(real.obstacles.size(), 1u);
  EXPECT_NEAR(real.obstacles[0].x, 1, 1e-9);
  ASSERT_EQ(real.neighbours.size(), 1u);
  EXPECT_EQ(real.neighbours[0].id, 1);
}

TEST(HilWorld, RadioReachesBothWaysWithinRangeOnly) {
  auto p = params();
  p.radio_max_range_m = 5;
  World w(p, 0.1, {uav_at(-3, 0, 1.5), uav_at(1, 0, 1.5), uav_at(9, 0, 1.5)}, 1);
  protocol::Command real_command;
  real_command.outbox.push_back({10, {1, 2, 3}});
  protocol::Command sim_command = test::command(0, 1.5, false);
  sim_command.outbox.push_back({10, {4, 5}});
  const auto silent = test::command(0, 1.5, false);
  w.set_measured(0, measured(0, 0, 1.5, 0, 0));
  w.advance({&real_command, &sim_command, &silent});
  // UAV 1 (1 m away) hears the real one; the real one hears UAV 1; UAV 2 (9 m from the real
  // vehicle, 8 m from UAV 1) hears neither: beyond the 5 m range.
  ASSERT_EQ(w.bundle(1).inbox.size(), 1u);
  EXPECT_EQ(w.bundle(1).inbox[0].sender, 0);
  ASSERT_EQ(w.bundle(0).inbox.size(), 1u);
  EXPECT_EQ(w.bundle(0).inbox[0].sender, 1);
  EXPECT_TRUE(w.bundle(2).inbox.empty());
}

}  // namespace
}  // namespace swarmsweep::world
