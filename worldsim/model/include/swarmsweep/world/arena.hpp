#pragma once

#include <Eigen/Core>
#include <vector>

namespace swarmsweep::world {

struct ArenaEdge {
  Eigen::Vector2d a, b;           // endpoints, counter-clockwise order
  Eigen::Vector2d inward_normal;  // unit
  // Signed distance of p from the edge's line; positive on the arena side.
  double signed_distance(const Eigen::Vector2d& p) const { return inward_normal.dot(p - a); }
};

// A convex polygon, vertices counter-clockwise.
class Arena {
 public:
  explicit Arena(std::vector<Eigen::Vector2d> vertices);
  static Arena square(double side_m);

  bool contains(const Eigen::Vector2d& p) const;
  const std::vector<ArenaEdge>& edges() const { return edges_; }
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }
  Eigen::Vector2d min_corner() const;
  Eigen::Vector2d max_corner() const;

 private:
  std::vector<Eigen::Vector2d> vertices_;
  std::vector<ArenaEdge> edges_;
  // Every edge's normal exactly (0, +-1) or (+-1, 0): contains() compares with the box's sides,
  // which gives the sign of each signed_distance() exactly (the world asks it every sub-step).
  bool box_ = false;
  Eigen::Vector2d box_lo_{0, 0}, box_hi_{0, 0};
};

}  // namespace swarmsweep::world
