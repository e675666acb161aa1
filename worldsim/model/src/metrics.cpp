#include "swarmsweep/world/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::world {

double median(std::vector<int> values) {
  if (values.empty()) return 0;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<long>(mid));
  return (lower + upper) / 2;
}

double uniformity(const std::vector<int>& visits) {
  if (visits.empty()) return 0;
  const double m = median(visits);
  double sum = 0;
  for (int v : visits) sum += std::abs(v - m);
  return -sum / static_cast<double>(visits.size());
}

double total_uniformity(const CoverageGrid& grid) { return uniformity(grid.arena_visits()); }

double local_uniformity(const CoverageGrid& grid, const Arena& arena, double region_m) {
  const Eigen::Vector2d lo = arena.min_corner(), hi = arena.max_corner();
  double sum = 0;
  int regions = 0;
  for (double y = lo.y(); y < hi.y() - 1e-9; y += region_m) {
    for (double x = lo.x(); x < hi.x() - 1e-9; x += region_m) {
      const auto v = grid.arena_visits_in({x, y}, {x + region_m, y + region_m});
      if (v.empty()) continue;
      sum += uniformity(v);
      ++regions;
    }
  }
  return regions ? sum / regions : 0;
}

}  // namespace swarmsweep::world
