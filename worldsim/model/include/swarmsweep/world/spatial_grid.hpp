// A uniform grid of the live UAVs' horizontal positions, rebuilt each step, so that "who is
// within r of this point" costs the UAVs nearby instead of the whole swarm.
// Queries return candidates, a superset of the UAVs within r, in ascending id order: callers
// apply their own exact test, in the order a loop over every UAV would, so that results (and
// the random draws they make) are the same as brute force, bit for bit.
#pragma once

#include "swarmsweep/world/uav_model.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace swarmsweep::world {

class SpatialGrid {
 public:
  // `cell_m`: the grid's cell side; queries with r up to it look at 3 x 3 cells.
  explicit SpatialGrid(double cell_m);

  void rebuild(const std::vector<UavState>& uavs);
  // Live UAVs whose horizontal distance to p may be <= r, into `out` (cleared): ascending ids, or
  // in no particular order with `sorted` false (for callers that order what they find themselves).
  void candidates(const Eigen::Vector2d& p, double r, std::vector<std::size_t>& out, bool sorted = true) const;

  double cell_m() const { return cell_m_; }

 private:
  int column(double x) const;
  int row(double y) const;

  double base_cell_m_;
  double cell_m_;
  // Cells are found by multiplying by this, not dividing by cell_m_: any monotone map used alike
  // for the UAVs and the query box keeps every UAV within r among the candidates.
  double per_cell_m_ = 1;
  Eigen::Vector2d origin_{0, 0};
  int nx_ = 0, ny_ = 0;
  std::vector<std::size_t> start_;  // cell c holds ids_[start_[c] .. start_[c + 1])
  std::vector<std::size_t> ids_;
  std::vector<int> cell_of_;        // per UAV, -1 if not live
  std::vector<std::size_t> live_;   // the live UAVs, ascending
  std::vector<std::size_t> fill_;   // rebuild(): the next free slot of each cell
};

}  // namespace swarmsweep::world
