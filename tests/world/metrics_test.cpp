#include "swarmsweep/world/metrics.hpp"

#include <gtest/gtest.h>

namespace swarmsweep::world {
namespace {

TEST(Median, OddCountIsTheMiddleValue) {
  // sorted: 1 3 4 7 9 -> 4
  EXPECT_DOUBLE_EQ(median({7, 1, 3, 9, 4}), 4.0);
}

TEST(Median, EvenCountIsTheMeanOfTheTwoMiddleValues) {
  // sorted: 1 2 5 8 -> (2 + 5) / 2 = 3.5 (neither 2, 5 nor the mean 4)
  EXPECT_DOUBLE_EQ(median({5, 1, 8, 2}), 3.5);
}

TEST(Uniformity, OddCountAgainstHandComputedValue) {
  // M = 4; |7-4|+|1-4|+|3-4|+|9-4|+|4-4| = 3+3+1+5+0 = 12; rho = -12/5
  EXPECT_DOUBLE_EQ(uniformity({7, 1, 3, 9, 4}), -2.4);
}

TEST(Uniformity, EvenCountUsesMeanOfTwoMiddleValues) {
  // M = 3.5; 1.5+2.5+4.5+1.5 = 10; rho = -10/4
  EXPECT_DOUBLE_EQ(uniformity({5, 1, 8, 2}), -2.5);
}

TEST(Uniformity, EqualCountsArePerfectlyUniform) { EXPECT_DOUBLE_EQ(uniformity({3, 3, 3, 3}), 0.0); }

TEST(Uniformity, EmptySetIsZero) { EXPECT_DOUBLE_EQ(uniformity({}), 0.0); }

TEST(Tcu, IsUniformityOverAllArenaCells) {
  // 4 m square: 16 cells, all visited once, then (0,0) twice more (3) and (3,3) once more (2).
  // 14 ones, a 3 and a 2: M = 1; sum |v-M| = 2 + 1 = 3; TCU = -3/16.
  CoverageGrid grid(Arena::square(4), 1.0);
  for (int iy = 0; iy < 4; ++iy)
    for (int ix = 0; ix < 4; ++ix) grid.visit({ix, iy});
  grid.visit({0, 0});
  grid.visit({0, 0});
  grid.visit({3, 3});
  EXPECT_DOUBLE_EQ(total_uniformity(grid), -3.0 / 16);
}

TEST(Lcu, IsTheMeanOverSixteenRegionsOfA40mArena) {
  // Every cell visited once, so 15 regions have rho 0 ... except: region (ix 0-9, iy 0-9) gets
  // 40 cells at 4 visits, 60 at 1 -> M = 1, rho = -(40*3)/100 = -1.2; and region (ix 10-19,
  // iy 0-9) is uniform at 5 visits -> rho 0. LCU = -1.2 / 16 = -0.075.
  CoverageGrid grid(Arena::square(40), 1.0);
  for (int iy = 0; iy < 40; ++iy)
    for (int ix = 0; ix < 40; ++ix) grid.visit({ix, iy});
  for (int i = 0; i < 40; ++i)
    for (int k = 0; k < 3; ++k) grid.visit({i % 10, i / 10});
  for (int iy = 0; iy < 10; ++iy)
    for (int ix = 10; ix < 20; ++ix)
      for (int k = 0; k < 4; ++k) grid.visit({ix, iy});
  EXPECT_DOUBLE_EQ(local_uniformity(grid, Arena::square(40), 10.0), -0.075);
}

TEST(Lcu, RegionsOfTenMetresHoldOneHundredCellsEach) {
  CoverageGrid grid(Arena::square(40), 1.0);
  EXPECT_EQ(grid.arena_visits_in({-20, -20}, {-10, -10}).size(), 100u);
}

}  // namespace
}  // namespace swarmsweep::world
