#pragma once

#include "swarmsweep/world/arena.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

namespace swarmsweep::world {

struct CellIndex {
  int ix = 0, iy = 0;
  bool operator==(const CellIndex&) const = default;
};

// Every cell a segment passes through, in order, starting with the cell of `from`. Where the
// segment crosses a cell corner exactly, both side cells are included (supercover).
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
  void visit_path(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                  const std::function<void(const CellIndex&)>& on_visit = {});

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

}  // namespace swarmsweep::world
