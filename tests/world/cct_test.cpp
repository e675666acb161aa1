// Coverage completeness and CCT: complete exactly when the last arena cell is first visited.
#include "world/test_util.hpp"
#include "swarmsweep/world/coverage_run.hpp"

#include <gtest/gtest.h>

namespace swarmsweep::world {
namespace {

TEST(CoverageGrid, CompleteExactlyWhenTheLastCellIsFirstVisited) {
  CoverageGrid grid(Arena::square(2), 1.0);  // 4 cells
  grid.visit({0, 0});
  grid.visit({1, 0});
  grid.visit({0, 1});
  grid.visit({0, 1});  // a repeat visit adds nothing to coverage
  ASSERT_FALSE(grid.complete());
  grid.visit({1, 1});
  EXPECT_TRUE(grid.complete());
}

TEST(CoverageGrid, CoveredFractionCountsCellsVisitedAtLeastOnce) {
  CoverageGrid grid(Arena::square(2), 1.0);
  grid.visit({0, 0});
  grid.visit({0, 0});
  grid.visit({1, 1});
  EXPECT_DOUBLE_EQ(grid.covered_fraction(), 0.5);  // 2 of 4
}

// A 3 m x 1 m strip (cells x = 0, 1, 2) and one UAV starting still at (0.5, 0.5, 1.5), heading +x,
// commanded to 1 m/s with sampling on. Semi-implicit Euler, 0.01 s substeps, 2 m/s^2:
// v reaches 1 m/s at substep 50 with x = 0.5 + 0.0002 * (1+...+50) = 0.755, then x grows by 0.01
// per substep, so x = 2 (the last cell) is crossed in substep 175, i.e. control step 18.
config::Scenario strip_scenario() {
  config::Scenario s;
  s.agents = 1;
  s.world.arena_polygon = {{0, 0}, {3, 0}, {3, 1}, {0, 1}};
  s.world.start.offset = 0.5 / 3;  // a point 0.5 m along the south edge, 0.5 m in
  s.world.start.width_m = s.world.start.depth_m = 0;
  s.world.start.inset_m = 0.5;
  s.world.start.heading_min_deg = s.world.start.heading_max_deg = 0;
  return s;
}

TEST(CoverageRun, CctIsTheStepOfTheLastCellsFirstVisit) {
  CoverageRun run(strip_scenario());
  const auto c = test::command(1.0, 1.5, true);
  for (int k = 0; k < 100 && !run.finished(); ++k) run.advance({&c});
  const auto r = run.record();
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(*r.cct_steps, 18);
}

TEST(CoverageRun, CctSecondsAreStepsTimesThePeriod) {
  CoverageRun run(strip_scenario());
  const auto c = test::command(1.0, 1.5, true);
  for (int k = 0; k < 100 && !run.finished(); ++k) run.advance({&c});
  EXPECT_NEAR(*run.record().cct_s, 1.8, 1e-9);  // 18 steps at 10 Hz
}

TEST(CoverageRun, CoverageBelowOneUntilTheCctStep) {
  CoverageRun run(strip_scenario());
  const auto c = test::command(1.0, 1.5, true);
  for (int k = 0; k < 100 && !run.finished(); ++k) run.advance({&c});
  const auto r = run.record();
  ASSERT_GE(r.coverage.size(), 19u);
  EXPECT_DOUBLE_EQ(r.coverage[17].covered_fraction, 2.0 / 3);  // after step 17: cells 0 and 1
}

TEST(CoverageRun, StopsAtCct) {
  CoverageRun run(strip_scenario());
  const auto c = test::command(1.0, 1.5, true);
  for (int k = 0; k < 100 && !run.finished(); ++k) run.advance({&c});
  EXPECT_EQ(run.world().step(), 18);
}

TEST(CoverageRun, TcuIsRecordedAtCct) {
  // Each of the three cells is visited exactly once by then: rho = 0.
  CoverageRun run(strip_scenario());
  const auto c = test::command(1.0, 1.5, true);
  for (int k = 0; k < 100 && !run.finished(); ++k) run.advance({&c});
  EXPECT_DOUBLE_EQ(run.record().tcu, 0.0);
}

}  // namespace
}  // namespace swarmsweep::world
