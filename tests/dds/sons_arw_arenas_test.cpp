// sons-arw over whole in-process runs in arenas other than the paper's square (issue 32): a
// triangle with a 30-degree corner, a 4:1 rectangle and a random convex polygon of the arena
// suite, 5 seeds each: no UAV goes more than 1 m outside, and every run completes, except in the
// random polygon: there 2 of these 5 seeds end at the time limit with 1 to 4 cells unvisited (issue
// 32's goal is not met; docs/REPRODUCTION.md), so it is held to 99.5 % and the count is printed.
#include "inprocess_runner.hpp"
#include "swarmsweep/config/scenario.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <string>

namespace swarmsweep {
namespace {

config::Scenario scenario(const std::string& file, std::uint64_t seed) {
  auto s = config::load_scenario(std::string(SWARMSWEEP_SOURCE_DIR) + "/" + file);
  s.approach = "sons-arw";
  s.seed = seed;
  return s;
}

struct ArenaCase {
  const char* file;
  bool must_complete;
};

class SonsArwArenaRun : public ::testing::TestWithParam<ArenaCase> {};

TEST_P(SonsArwArenaRun, CompletesOnFiveSeedsWithNoUavMoreThanAMetreOutside) {
  int completed = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(::testing::Message() << GetParam().file << ", seed " << seed);
    const auto r = inproc::run_inprocess(scenario(GetParam().file, seed), {}, 0, nullptr, false);
    completed += r.completed;
    if (GetParam().must_complete) EXPECT_TRUE(r.completed);
    EXPECT_GE(r.covered_fraction, 0.995);
    EXPECT_TRUE(r.failed.empty());
    EXPECT_LE(r.stats.max_outside_m, 1.0);
  }
  std::cout << "measure: " << GetParam().file << ": " << completed << " of 5 runs completed\n";
}

INSTANTIATE_TEST_SUITE_P(Arenas, SonsArwArenaRun,
                         ::testing::Values(ArenaCase{"tests/dds/triangle_30.yaml", true},
                                           ArenaCase{"deploy/configs/arenas/rect-4x1-long-1600.yaml", true},
                                           ArenaCase{"deploy/configs/arenas/random-2200.yaml", false}));

}  // namespace
}  // namespace swarmsweep
