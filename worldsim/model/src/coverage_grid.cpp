#include "swarmsweep/world/coverage_grid.hpp"

#include <cmath>
#include <limits>

namespace swarmsweep::world {

std::vector<CellIndex> supercover(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                  const Eigen::Vector2d& origin, double cell_m) {
  const Eigen::Vector2d a = (from - origin) / cell_m;
  const Eigen::Vector2d b = (to - origin) / cell_m;
  CellIndex c{static_cast<int>(std::floor(a.x())), static_cast<int>(std::floor(a.y()))};
  const CellIndex end{static_cast<int>(std::floor(b.x())), static_cast<int>(std::floor(b.y()))};
  std::vector<CellIndex> cells{c};
  const Eigen::Vector2d d = b - a;
  const int sx = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0);
  const int sy = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  constexpr double inf = std::numeric_limits<double>::infinity();
  // Parameter t in [0, 1] along the segment at which the next vertical / horizontal line is hit.
  double tx = sx ? ((c.ix + (sx > 0 ? 1 : 0)) - a.x()) / d.x() : inf;
  double ty = sy ? ((c.iy + (sy > 0 ? 1 : 0)) - a.y()) / d.y() : inf;
  const double dtx = sx ? 1.0 / std::abs(d.x()) : inf;
  const double dty = sy ? 1.0 / std::abs(d.y()) : inf;
  constexpr double kCornerEps = 1e-12;
  const int max_steps = std::abs(end.ix - c.ix) + std::abs(end.iy - c.iy);
  for (int n = 0; n < max_steps && !(c == end); ++n) {
    if (std::abs(tx - ty) <= kCornerEps) {
      // Through a corner: the two side cells are touched too.
      cells.push_back({c.ix + sx, c.iy});
      cells.push_back({c.ix, c.iy + sy});
      c.ix += sx;
      c.iy += sy;
      tx += dtx;
      ty += dty;
      ++n;
    } else if (tx < ty) {
      c.ix += sx;
      tx += dtx;
    } else {
      c.iy += sy;
      ty += dty;
    }
    cells.push_back(c);
  }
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
  return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
}

bool CoverageGrid::in_arena(const CellIndex& c) const { return in_grid(c) && inside_[index(c)]; }

bool CoverageGrid::visit(const CellIndex& c) {
  if (!in_arena(c)) return false;
  if (visits_[index(c)]++ == 0) ++covered_;
  return true;
}

void CoverageGrid::visit_path(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                              const std::function<void(const CellIndex&)>& on_visit) {
  const auto cells = supercover(from, to, origin_, cell_m_);
  for (std::size_t i = 1; i < cells.size(); ++i) {
    if (visit(cells[i]) && on_visit) on_visit(cells[i]);
  }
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
  std::vector<int> out;
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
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
