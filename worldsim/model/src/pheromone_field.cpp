#include "swarmsweep/world/pheromone_field.hpp"

#include <algorithm>

namespace swarmsweep::world {

PheromoneField::PheromoneField(const CoverageGrid& grid)
    : grid_(&grid), levels_(static_cast<std::size_t>(grid.nx()) * grid.ny(), 0.0) {}

void PheromoneField::deposit(const CellIndex& c, double units) {
  if (grid_->in_arena(c)) levels_[static_cast<std::size_t>(c.iy) * grid_->nx() + c.ix] += units;
}

void PheromoneField::evaporate(double units) {
  for (auto& l : levels_) l = std::max(0.0, l - units);
}

double PheromoneField::level(const CellIndex& c) const {
  return grid_->in_arena(c) ? levels_[static_cast<std::size_t>(c.iy) * grid_->nx() + c.ix] : 0.0;
}

double PheromoneField::level_at(const Eigen::Vector2d& p) const { return level(grid_->cell_of(p)); }

}  // namespace swarmsweep::world
