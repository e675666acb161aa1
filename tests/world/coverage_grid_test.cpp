#include "swarmsweep/world/coverage_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace swarmsweep::world {
namespace {

// arena_visits_in() as its definition says, over every cell of the grid.
std::vector<int> visits_in_by_scan(const CoverageGrid& grid, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  std::vector<int> out;
  for (int iy = 0; iy < grid.ny(); ++iy) {
    for (int ix = 0; ix < grid.nx(); ++ix) {
      const auto c = grid.cell_centre({ix, iy});
      if (!grid.in_arena({ix, iy})) continue;
      if (c.x() >= lo.x() && c.x() < hi.x() && c.y() >= lo.y() && c.y() < hi.y()) out.push_back(grid.visits({ix, iy}));
    }
  }
  return out;
}

TEST(CoverageGrid, VisitsInARegionAreThoseOfAScanOfEveryCell) {
  std::mt19937_64 rng(3);
  for (const double cell : {1.0, 0.5, 0.3, 0.7}) {
    std::vector<Eigen::Vector2d> hexagon;
    for (int k = 0; k < 6; ++k) hexagon.emplace_back(9 * std::cos(0.2 + k * M_PI / 3), 9 * std::sin(0.2 + k * M_PI / 3));
    for (const auto& arena : {Arena::square(20), Arena(hexagon)}) {
      CoverageGrid grid(arena, cell);
      std::uniform_int_distribution<int> ix(0, grid.nx() - 1), iy(0, grid.ny() - 1);
      for (int k = 0; k < 3000; ++k) grid.visit({ix(rng), iy(rng)});
      std::uniform_real_distribution<double> u(-12, 12);
      for (int k = 0; k < 300; ++k) {
        const Eigen::Vector2d lo(u(rng), u(rng));
        const Eigen::Vector2d hi = lo + Eigen::Vector2d(std::abs(u(rng)), std::abs(u(rng)));
        ASSERT_EQ(grid.arena_visits_in(lo, hi), visits_in_by_scan(grid, lo, hi)) << lo.transpose() << " " << hi.transpose();
      }
      // Region sides exactly on cell centres: a centre on lo is in, one on hi is out.
      const auto c = grid.cell_centre({grid.nx() / 2, grid.ny() / 2});
      const auto d = grid.cell_centre({grid.nx() / 2 + 3, grid.ny() / 2 + 2});
      EXPECT_EQ(grid.arena_visits_in(c, d), visits_in_by_scan(grid, c, d));
      EXPECT_EQ(grid.arena_visits_in(c, d).size(), 6u);
    }
  }
}

}  // namespace
}  // namespace swarmsweep::world
