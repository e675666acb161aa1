// Scattered start (SPEC section 6, issue 4): 25 UAVs placed at random in the southern start area
// self-organise into the caterpillar formation, and the brain sets off on a complete, settled
// formation rather than on the start timeout.
#include "sons_swarm.hpp"

#include <gtest/gtest.h>

#include <iostream>

namespace swarmsweep {
namespace {

// Measured over seeds 1-40 (SoNS-RW, the paper's arena): the brain set off after 88 to 278 steps.
// The bound leaves room for other seeds and stays well inside the 600-step (60 s) start timeout.
constexpr int kBoundSteps = 400;

class ScatteredStart : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(ScatteredStart, SelfOrganisesIntoTheCaterpillarWithinTheBound) {
  auto scenario = sons_scenario("sons-rw", GetParam());
  scenario.world.sons_start.formed = false;
  Swarm swarm(scenario);
  const auto go_step = run_until_go(swarm, kBoundSteps);
  std::cout << "[ SoNS     ] scattered start, seed " << GetParam() << ": brain set off at step " << go_step << "\n";
  RecordProperty("go_step", std::to_string(go_step));
  ASSERT_GE(go_step, 0) << "no complete formation within " << kBoundSteps << " steps";

  std::string list;
  for (const auto& p : hierarchy_problems(swarm)) list += "\n  " + p;
  EXPECT_TRUE(list.empty()) << list;
  EXPECT_EQ(swarm.node(0).subtree_count(), 25);
  EXPECT_LT(worst_pose_error_m(swarm), 0.1);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ScatteredStart, ::testing::Values(1, 3, 7, 11, 13, 16));

}  // namespace
}  // namespace swarmsweep
