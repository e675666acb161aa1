#include "swarmsweep/world/arena.hpp"

#include <stdexcept>

namespace swarmsweep::world {

Arena::Arena(std::vector<Eigen::Vector2d> vertices) : vertices_(std::move(vertices)) {
  if (vertices_.size() < 3) throw std::invalid_argument("an arena needs at least 3 vertices");
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const auto& a = vertices_[i];
    const auto& b = vertices_[(i + 1) % vertices_.size()];
    const Eigen::Vector2d d = (b - a).normalized();
    edges_.push_back({a, b, Eigen::Vector2d(-d.y(), d.x())});
  }
}

Arena Arena::square(double side_m) {
  const double h = side_m / 2;
  return Arena({{-h, -h}, {h, -h}, {h, h}, {-h, h}});
}

bool Arena::contains(const Eigen::Vector2d& p) const {
  for (const auto& e : edges_) {
    if (e.signed_distance(p) < 0) return false;
  }
  return true;
}

Eigen::Vector2d Arena::min_corner() const {
  Eigen::Vector2d m = vertices_.front();
  for (const auto& v : vertices_) m = m.cwiseMin(v);
  return m;
}

Eigen::Vector2d Arena::max_corner() const {
  Eigen::Vector2d m = vertices_.front();
  for (const auto& v : vertices_) m = m.cwiseMax(v);
  return m;
}

}  // namespace swarmsweep::world
