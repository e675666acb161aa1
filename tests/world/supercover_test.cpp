#include "swarmsweep/world/coverage_grid.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

namespace swarmsweep::world {
namespace {

using Cells = std::vector<CellIndex>;
const Eigen::Vector2d kOrigin(0, 0);

TEST(Supercover, HorizontalSegmentListsEveryCellCrossed) {
  const Cells expected{{0, 1}, {1, 1}, {2, 1}, {3, 1}};
  EXPECT_EQ(supercover({0.5, 1.5}, {3.2, 1.5}, kOrigin, 1.0), expected);
}

TEST(Supercover, HorizontalSegmentBackwards) {
  const Cells expected{{3, 0}, {2, 0}, {1, 0}};
  EXPECT_EQ(supercover({3.7, 0.4}, {1.1, 0.4}, kOrigin, 1.0), expected);
}

TEST(Supercover, VerticalSegmentListsEveryCellCrossed) {
  const Cells expected{{2, 3}, {2, 2}, {2, 1}, {2, 0}};
  EXPECT_EQ(supercover({2.5, 3.9}, {2.5, 0.1}, kOrigin, 1.0), expected);
}

TEST(Supercover, DiagonalThroughCornersIncludesBothSideCells) {
  // (0.5,0.5)->(2.5,2.5) passes the corners (1,1) and (2,2).
  const Cells expected{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 1}, {1, 2}, {2, 2}};
  EXPECT_EQ(supercover({0.5, 0.5}, {2.5, 2.5}, kOrigin, 1.0), expected);
}

TEST(Supercover, DiagonalThroughCornersWithOffsetOriginAndCellSize) {
  // Same geometry scaled by 2 and shifted by (-20,-20).
  const Cells expected{{0, 0}, {1, 0}, {0, 1}, {1, 1}, {2, 1}, {1, 2}, {2, 2}};
  EXPECT_EQ(supercover({-19, -19}, {-15, -15}, {-20, -20}, 2.0), expected);
}

TEST(Supercover, GeneralDiagonalListsTheCellsInOrder) {
  // From (0.2,0.3) along (3.5,1.6): x = 1,2,3 at t = 0.229, 0.514, 0.8; y = 1 at t = 0.4375.
  const Cells expected{{0, 0}, {1, 0}, {1, 1}, {2, 1}, {3, 1}};
  EXPECT_EQ(supercover({0.2, 0.3}, {3.7, 1.9}, kOrigin, 1.0), expected);
}

TEST(Supercover, GeneralDiagonalIsAFourConnectedPath) {
  const auto cells = supercover({0.3, 4.8}, {7.9, 0.45}, kOrigin, 1.0);
  ASSERT_EQ(cells.size(), 1u + 7 + 4);  // every x and y line crossed once
  for (std::size_t i = 1; i < cells.size(); ++i) {
    EXPECT_EQ(std::abs(cells[i].ix - cells[i - 1].ix) + std::abs(cells[i].iy - cells[i - 1].iy), 1) << i;
  }
}

TEST(Supercover, SegmentInsideOneCellGivesOnlyThatCell) {
  const Cells expected{{1, 2}};
  EXPECT_EQ(supercover({1.1, 2.2}, {1.8, 2.9}, kOrigin, 1.0), expected);
}

TEST(VisitPath, CountsEnteredCellsButNotTheStartCell) {
  CoverageGrid grid(Arena::square(4), 1.0);  // origin (-2,-2), cells 0..3
  grid.visit_path({-1.5, -1.5}, {1.5, -1.5});
  EXPECT_EQ(grid.visits({0, 0}), 0);
}

TEST(VisitPath, CountsEachEnteredCellOnce) {
  CoverageGrid grid(Arena::square(4), 1.0);
  grid.visit_path({-1.5, -1.5}, {1.5, -1.5});  // enters (1,0), (2,0), (3,0)
  EXPECT_EQ(grid.covered_cells(), 3u);
}

TEST(VisitPath, IgnoresCellsOutsideTheArena) {
  CoverageGrid grid(Arena::square(4), 1.0);
  grid.visit_path({0.5, -1.5}, {3.5, -1.5});  // (2,0) start, (3,0) counted, (4,0) and (5,0) outside
  EXPECT_EQ(grid.covered_cells(), 1u);
}

TEST(VisitPath, IgnoresGridCellsOutsideAPolygonArena) {
  // Triangle (0,0),(4,0),(0,4): along y = 3.5 only the start cell (0,3) has its centre inside.
  CoverageGrid grid(Arena({{0, 0}, {4, 0}, {0, 4}}), 1.0);
  grid.visit_path({0.5, 3.5}, {3.5, 3.5});
  EXPECT_EQ(grid.covered_cells(), 0u);
}

}  // namespace
}  // namespace swarmsweep::world
