#include "swarmsweep/world/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace swarmsweep::world {

namespace {
// A swarm spread far apart (one UAV far outside the arena) must not make a huge grid:
// beyond this many cells per UAV, the cells grow instead.
constexpr double kMaxCellsPerUav = 4;
constexpr double kMinCells = 64;
}  // namespace

SpatialGrid::SpatialGrid(double cell_m) : base_cell_m_(cell_m), cell_m_(cell_m) {
  if (!(cell_m > 0) || !std::isfinite(cell_m)) throw std::invalid_argument("spatial grid cell must be > 0");
}

// Clamped first, then truncated: the same as the floor clamped, without libm's floor.
int SpatialGrid::column(double x) const {
  return static_cast<int>(std::clamp((x - origin_.x()) * per_cell_m_, 0.0, static_cast<double>(nx_ - 1)));
}

int SpatialGrid::row(double y) const {
  return static_cast<int>(std::clamp((y - origin_.y()) * per_cell_m_, 0.0, static_cast<double>(ny_ - 1)));
}

void SpatialGrid::rebuild(const std::vector<UavState>& uavs) {
  Eigen::Vector2d lo(0, 0), hi(0, 0);
  std::size_t live = 0;
  for (const auto& u : uavs) {
    if (!u.alive || !u.position.head<2>().allFinite()) continue;
    const Eigen::Vector2d p = u.position.head<2>();
    lo = live ? lo.cwiseMin(p) : p;
    hi = live ? hi.cwiseMax(p) : p;
    ++live;
  }
  origin_ = lo;
  const Eigen::Vector2d extent = hi - lo;
  const double max_cells = std::max(kMinCells, kMaxCellsPerUav * static_cast<double>(live));
  cell_m_ = std::max(base_cell_m_, std::sqrt(extent.x() * extent.y() / max_cells));
  cell_m_ = std::max({cell_m_, extent.x() / max_cells, extent.y() / max_cells});
  nx_ = static_cast<int>(std::floor(extent.x() / cell_m_)) + 1;
  ny_ = static_cast<int>(std::floor(extent.y() / cell_m_)) + 1;
  per_cell_m_ = 1 / cell_m_;
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  start_.assign(cells + 1, 0);
  cell_of_.assign(uavs.size(), -1);
  for (std::size_t i = 0; i < uavs.size(); ++i) {
    const auto& u = uavs[i];
    if (!u.alive || !u.position.head<2>().allFinite()) continue;
    cell_of_[i] = row(u.position.y()) * nx_ + column(u.position.x());
    ++start_[static_cast<std::size_t>(cell_of_[i]) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  ids_.resize(live);
  live_.resize(live);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0, k = 0; i < uavs.size(); ++i) {
    if (cell_of_[i] < 0) continue;
    ids_[fill_[static_cast<std::size_t>(cell_of_[i])]++] = i;  // ascending within a cell
    live_[k++] = i;
  }
}

void SpatialGrid::candidates(const Eigen::Vector2d& p, double r, std::vector<std::size_t>& out, bool sorted) const {
  out.clear();
  if (ids_.empty() || !(r >= 0) || !p.allFinite()) return;
  const int x0 = column(p.x() - r), x1 = column(p.x() + r);
  const int y0 = row(p.y() - r), y1 = row(p.y() + r);
  if (x0 == 0 && y0 == 0 && x1 == nx_ - 1 && y1 == ny_ - 1) {  // the whole grid: a small or tight swarm
    out.assign(live_.begin(), live_.end());
    return;
  }
  // Cells are row-major and ids_ is laid out by cell, so a row's cells x0..x1 are one span.
  for (int y = y0; y <= y1; ++y) {
    const auto first = start_[static_cast<std::size_t>(y * nx_ + x0)];
    const auto last = start_[static_cast<std::size_t>(y * nx_ + x1) + 1];
    out.insert(out.end(), ids_.begin() + static_cast<std::ptrdiff_t>(first), ids_.begin() + static_cast<std::ptrdiff_t>(last));
  }
  if (!sorted || (x1 == x0 && y1 == y0)) return;
  if (out.size() == live_.size()) {
    out.assign(live_.begin(), live_.end());
    return;
  }
  if (out.size() * 8 < cell_of_.size()) {
    std::sort(out.begin(), out.end());
    return;
  }
  // Many of the swarm (a dense swarm, a long range): marking them and reading the marks back in id
  // order is cheaper than sorting them.
  thread_local std::vector<std::uint8_t> marks;
  marks.assign(cell_of_.size(), 0);
  for (const std::size_t id : out) marks[id] = 1;
  out.clear();
  for (std::size_t id = 0; id < marks.size(); ++id) {
    if (marks[id]) out.push_back(id);
  }
}

}  // namespace swarmsweep::world
