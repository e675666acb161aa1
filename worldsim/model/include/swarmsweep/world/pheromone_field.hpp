#pragma once

#include "swarmsweep/world/coverage_grid.hpp"

#include <vector>

namespace swarmsweep::world {

// Virtual pheromone on the arena's cells (PM): deposits add, evaporation is linear down to zero.
class PheromoneField {
 public:
  explicit PheromoneField(const CoverageGrid& grid);

  void deposit(const CellIndex& c, double units);
  void evaporate(double units);
  double level(const CellIndex& c) const;
  // Level of the cell under p; 0 outside the arena.
  double level_at(const Eigen::Vector2d& p) const;

 private:
  const CoverageGrid* grid_;
  std::vector<double> levels_;
};

}  // namespace swarmsweep::world
