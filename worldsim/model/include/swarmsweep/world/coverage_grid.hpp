#pragma once

#include "swarmsweep/world/arena.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <cmath>
#include <limits>
#include <vector>

namespace swarmsweep::world {

struct CellIndex {
  int ix = 0, iy = 0;
  bool operator==(const CellIndex&) const = default;
};

// static_cast<int>(std::floor(v)) for v within int's range, without libm's call (no SSE4.1 on
// the baseline x86-64): the world asks it twice per UAV per sub-step.
inline int floor_to_int(double v) {
  const int t = static_cast<int>(v);
  return t - (v < t);
}

// Calls f for every cell a segment passes through, in order, starting with the cell of `from`.
// Where the segment crosses a cell corner exactly, both side cells are included (supercover).
template <class F>
void walk_supercover(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Eigen::Vector2d& origin,
                     double cell_m, F&& f);
// The same cells, as a list.
std::vector<CellIndex> supercover(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                  const Eigen::Vector2d& origin, double cell_m);

// The arena's cells (those whose centre lies inside it) and their visit counts v_i.
class CoverageGrid {
 public:
  CoverageGrid(const Arena& arena, double cell_m);

  CellIndex cell_of(const Eigen::Vector2d& p) const;
  bool in_arena(const CellIndex& c) const;
  // Counts a visit to c if it is an arena cell; returns whether it counted.
  bool visit(const CellIndex& c);
  // Counts every cell entered on the way from `from` to `to` (not the cell of `from`), calling
  // on_visit for each counted cell.
  template <class OnVisit>
  void visit_path(const Eigen::Vector2d& from, const Eigen::Vector2d& to, OnVisit&& on_visit) {
    bool first = true;
    walk_supercover(from, to, origin_, cell_m_, [&](const CellIndex& c) {
      if (first) {
        first = false;
      } else if (visit(c)) {
        on_visit(c);
      }
    });
  }
  void visit_path(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
    visit_path(from, to, [](const CellIndex&) {});
  }

  int visits(const CellIndex& c) const;
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double cell_m() const { return cell_m_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  Eigen::Vector2d cell_centre(const CellIndex& c) const;
  std::size_t arena_cells() const { return arena_cells_; }
  std::size_t covered_cells() const { return covered_; }
  double covered_fraction() const;
  bool complete() const { return covered_ == arena_cells_; }
  // Visit counts of the arena cells, row by row (y, then x).
  std::vector<int> arena_visits() const;
  // The same, restricted to cells whose centre lies in [lo, hi).
  std::vector<int> arena_visits_in(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;

 private:
  std::size_t index(const CellIndex& c) const { return static_cast<std::size_t>(c.iy) * nx_ + c.ix; }
  bool in_grid(const CellIndex& c) const { return c.ix >= 0 && c.iy >= 0 && c.ix < nx_ && c.iy < ny_; }

  Eigen::Vector2d origin_;
  double cell_m_;
  int nx_, ny_;
  std::vector<std::uint8_t> inside_;
  std::vector<int> visits_;
  std::size_t arena_cells_ = 0;
  std::size_t covered_ = 0;
};

template <class F>
void walk_supercover(const Eigen::Vector2d& from, const Eigen::Vector2d& to, const Eigen::Vector2d& origin,
                     double cell_m, F&& f) {
  const Eigen::Vector2d a = (from - origin) / cell_m;
  const Eigen::Vector2d b = (to - origin) / cell_m;
  CellIndex c{floor_to_int(a.x()), floor_to_int(a.y())};
  const CellIndex end{floor_to_int(b.x()), floor_to_int(b.y())};
  f(c);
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
      f(CellIndex{c.ix + sx, c.iy});
      f(CellIndex{c.ix, c.iy + sy});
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
    f(c);
  }
}

}  // namespace swarmsweep::world
