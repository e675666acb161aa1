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
  box_ = true;
  for (const auto& e : edges_) {
    const Eigen::Vector2d& n = e.inward_normal;
    if (n.x() == 0 && n.y() == 1) box_lo_.y() = e.a.y();
    else if (n.x() == 0 && n.y() == -1) box_hi_.y() = e.a.y();
    else if (n.y() == 0 && n.x() == 1) box_lo_.x() = e.a.x();
    else if (n.y() == 0 && n.x() == -1) box_hi_.x() = e.a.x();
    else box_ = false;
  }
}

Arena Arena::square(double side_m) {
  const double h = side_m / 2;
  return Arena({{-h, -h}, {h, -h}, {h, h}, {-h, h}});
}

bool Arena::contains(const Eigen::Vector2d& p) const {
  if (box_) return !(p.x() < box_lo_.x() || p.x() > box_hi_.x() || p.y() < box_lo_.y() || p.y() > box_hi_.y());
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
