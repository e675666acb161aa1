#include "swarmsweep/world/coverage_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmsweep::world {

std::vector<CellIndex> supercover(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                  const Eigen::Vector2d& origin, double cell_m) {
  std::vector<CellIndex> cells;
  walk_supercover(from, to, origin, cell_m, [&](const CellIndex& c) { cells.push_back(c); });
  return cells;
}

CoverageGrid::CoverageGrid(const Arena& arena, double cell_m) : origin_(arena.min_corner()), cell_m_(cell_m) {
  const Eigen::Vector2d size = arena.max_corner() - origin_;
  nx_ = static_cast<int>(std::ceil(size.x() / cell_m - 1e-9));
  ny_ = static_cast<int>(std::ceil(size.y() / cell_m - 1e-9));
  inside_.assign(static_cast<std::size_t>(nx_) * ny_, 0);
  visits_.assign(inside_.size(), 0);
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      if (arena.contains(cell_centre({ix, iy}))) {
        inside_[index({ix, iy})] = 1;
        ++arena_cells_;
      }
    }
  }
}

CellIndex CoverageGrid::cell_of(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = (p - origin_) / cell_m_;
  return {floor_to_int(q.x()), floor_to_int(q.y())};
}

bool CoverageGrid::in_arena(const CellIndex& c) const { return in_grid(c) && inside_[index(c)]; }

bool CoverageGrid::visit(const CellIndex& c) {
  if (!in_arena(c)) return false;
  if (visits_[index(c)]++ == 0) ++covered_;
  return true;
}

int CoverageGrid::visits(const CellIndex& c) const { return in_grid(c) ? visits_[index(c)] : 0; }

Eigen::Vector2d CoverageGrid::cell_centre(const CellIndex& c) const {
  return origin_ + cell_m_ * Eigen::Vector2d(c.ix + 0.5, c.iy + 0.5);
}

double CoverageGrid::covered_fraction() const {
  return arena_cells_ ? static_cast<double>(covered_) / static_cast<double>(arena_cells_) : 1.0;
}

std::vector<int> CoverageGrid::arena_visits() const {
  std::vector<int> out;
  out.reserve(arena_cells_);
  for (std::size_t i = 0; i < visits_.size(); ++i) {
    if (inside_[i]) out.push_back(visits_[i]);
  }
  return out;
}

std::vector<int> CoverageGrid::arena_visits_in(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const {
  // Only the rows and columns near [lo, hi) are looked at (one more on each side than the centres
  // could need), each still by the exact test on its centre: the same cells as a scan of all.
  const auto index_near = [&](double v, double o, int n) {
    return floor_to_int(std::clamp((v - o) / cell_m_ - 0.5, -2.0, static_cast<double>(n) + 1));
  };
  const auto first = [&](double v, double o, int n) { return std::max(0, index_near(v, o, n) - 1); };
  const auto last = [&](double v, double o, int n) { return std::min(n - 1, index_near(v, o, n) + 1); };
  std::vector<int> out;
  if (!(lo.x() < hi.x() && lo.y() < hi.y())) return out;
  const int x0 = first(lo.x(), origin_.x(), nx_), x1 = last(hi.x(), origin_.x(), nx_);
  const int y0 = first(lo.y(), origin_.y(), ny_), y1 = last(hi.y(), origin_.y(), ny_);
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const auto centre = cell_centre({ix, iy});
      if (!inside_[index({ix, iy})]) continue;
      if (centre.x() >= lo.x() && centre.x() < hi.x() && centre.y() >= lo.y() && centre.y() < hi.y()) {
        out.push_back(visits_[index({ix, iy})]);
      }
    }
  }
  return out;
}

}  // namespace swarmsweep::world
