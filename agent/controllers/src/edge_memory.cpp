#include "swarmsweep/controllers/edge_memory.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <cmath>
#include <limits>

namespace swarmsweep::controllers {

EdgeMemory::EdgeMemory(double match_deg, double match_m)
    : match_cos_(std::cos(hal::deg2rad(match_deg))), match_m_(match_m) {}

std::size_t EdgeMemory::observe(const Eigen::Vector2d& from, double distance, const Eigen::Vector2d& normal) {
  const Eigen::Vector2d n = normal.normalized();
  const double offset = distance - n.dot(from);
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    auto& e = edges_[i];
    if (e.normal.dot(n) < match_cos_ || std::abs(e.distance(from) - distance) > match_m_) continue;
    e.normal = n;
    e.offset = offset;
    return i;
  }
  edges_.push_back({n, offset, false});
  return edges_.size() - 1;
}

double EdgeMemory::clearance(const Eigen::Vector2d& p) const {
  double out = std::numeric_limits<double>::infinity();
  for (const auto& e : edges_) out = std::min(out, e.distance(p));
  return out;
}

}  // namespace swarmsweep::controllers
