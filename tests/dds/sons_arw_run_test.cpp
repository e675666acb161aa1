// sons-arw (beyond the paper) over whole in-process runs of the paper's scenario: it completes,
// keeps every UAV inside, and covers more uniformly than SoNS-RW on the same seeds.
#include "swarmsweep/config/scenario.hpp"
#include "inprocess_runner.hpp"

#include <gtest/gtest.h>

namespace swarmsweep {
namespace {

config::Scenario scenario(const std::string& approach, std::uint64_t seed) {
  config::Scenario s;  // the paper's defaults: 25 agents, 40 m arena, formed start
  s.approach = approach;
  s.seed = seed;
  return s;
}

TEST(SonsArwRun, CompletesOnTenSeedsWithNoUavMoreThanAMetreOutside) {
  double arw_tcu = 0, rw_tcu = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    const auto r = inproc::run_inprocess(scenario("sons-arw", seed), {}, 0, nullptr, false);
    EXPECT_TRUE(r.completed);
    EXPECT_TRUE(r.failed.empty());
    EXPECT_LE(r.stats.max_outside_m, 1.0);
    arw_tcu += r.tcu;
    rw_tcu += inproc::run_inprocess(scenario("sons-rw", seed), {}, 0, nullptr, false).tcu;
  }
  EXPECT_GT(arw_tcu / 10, rw_tcu / 10);  // TCU is at most 0; nearer 0 is more uniform
}

}  // namespace
}  // namespace swarmsweep
