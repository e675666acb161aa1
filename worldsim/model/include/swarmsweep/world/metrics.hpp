#pragma once

#include "swarmsweep/world/coverage_grid.hpp"

#include <vector>

namespace swarmsweep::world {

// M(v): the middle value, or the mean of the two middle values for an even count.
double median(std::vector<int> values);
// rho(v) = -(1/c) sum_i |v_i - M(v)|; 0 for an empty set.
double uniformity(const std::vector<int>& visits);
// TCU: rho over all arena cells.
double total_uniformity(const CoverageGrid& grid);
// LCU: mean rho over the region_m x region_m squares tiling the arena's bounding box (squares
// holding no arena cell are skipped).
double local_uniformity(const CoverageGrid& grid, const Arena& arena, double region_m);

}  // namespace swarmsweep::world
