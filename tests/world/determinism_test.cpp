// Same seed and same commands => identical visit counts (and identical sensing).
#include "world/test_util.hpp"
#include "swarmsweep/world/coverage_run.hpp"

#include <gtest/gtest.h>

namespace swarmsweep::world {
namespace {

// A tiny closed-loop "controller": turn while any edge is seen, otherwise fly straight, and
// broadcast every step. Commands depend on the (noisy) bundle, so world noise matters too.
protocol::Command react(const protocol::SensorBundle& b) {
  auto c = test::command(1.0, 1.5, true, b.edges.empty() && b.obstacles.empty() ? 0.0 : 1.5);
  c.outbox = {{5.0, {static_cast<std::uint8_t>(b.agent_id)}}};
  return c;
}

void run_closed_loop(CoverageRun& run, int steps) {
  for (int k = 0; k < steps && !run.finished(); ++k) {
    std::vector<protocol::Command> cmds;
    for (std::size_t i = 0; i < run.world().size(); ++i) cmds.push_back(react(run.world().bundle(i)));
    std::vector<const protocol::Command*> ptrs;
    for (const auto& c : cmds) ptrs.push_back(&c);
    run.advance(ptrs);
  }
}

config::Scenario noisy_scenario(std::uint64_t seed) {
  config::Scenario s;
  s.seed = seed;
  s.world.camera_noise_m = 0.05;
  s.world.relpos_noise_m = 0.1;
  s.world.radio_loss_probability = 0.3;
  return s;
}

TEST(Determinism, SameSeedSameCommandsSameVisitCounts) {
  CoverageRun a(noisy_scenario(5)), b(noisy_scenario(5));
  run_closed_loop(a, 300);
  run_closed_loop(b, 300);
  EXPECT_EQ(a.world().coverage().arena_visits(), b.world().coverage().arena_visits());
}

TEST(Determinism, SameSeedSameBundles) {
  CoverageRun a(noisy_scenario(5)), b(noisy_scenario(5));
  run_closed_loop(a, 100);
  run_closed_loop(b, 100);
  for (std::size_t i = 0; i < a.world().size(); ++i) EXPECT_EQ(a.world().bundle(i), b.world().bundle(i)) << i;
}

TEST(Determinism, DifferentSeedDifferentVisitCounts) {
  CoverageRun a(noisy_scenario(5)), b(noisy_scenario(6));
  run_closed_loop(a, 300);
  run_closed_loop(b, 300);
  EXPECT_NE(a.world().coverage().arena_visits(), b.world().coverage().arena_visits());
}

TEST(Determinism, TwoWorldsWithSameStartAndSeedAgree) {
  config::WorldParams p;
  p.camera_noise_m = 0.05;
  const std::vector<UavState> start{test::uav_at(-15, -15, 1.5, 30), test::uav_at(10, 5, 1.5, 200)};
  World a(p, 0.1, start, 9), b(p, 0.1, start, 9);
  for (int k = 0; k < 400; ++k) {
    const auto ca0 = react(a.bundle(0)), ca1 = react(a.bundle(1));
    const auto cb0 = react(b.bundle(0)), cb1 = react(b.bundle(1));
    a.advance({&ca0, &ca1});
    b.advance({&cb0, &cb1});
  }
  EXPECT_EQ(a.coverage().arena_visits(), b.coverage().arena_visits());
}

}  // namespace
}  // namespace swarmsweep::world
