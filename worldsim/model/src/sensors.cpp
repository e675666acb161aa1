#include "swarmsweep/world/sensors.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::world {

Eigen::Vector3d to_body(const Eigen::Vector3d& w, double yaw) {
  const Eigen::Vector2d h = hal::rotate(w.head<2>(), -yaw);
  return {h.x(), h.y(), w.z()};
}

namespace {

// Does segment ab meet the axis-aligned square |x|,|y| <= h (Liang-Barsky clipping)?
bool segment_meets_square(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double h) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector2d d = b - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() + h, h - a.x(), a.y() + h, h - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

template <class T>
void keep_nearest(std::vector<std::pair<double, T>>& items, std::size_t cap, std::vector<T>& out) {
  std::stable_sort(items.begin(), items.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (std::size_t i = 0; i < items.size() && i < cap; ++i) out.push_back(items[i].second);
}

}  // namespace

std::vector<protocol::EdgeDetection> detect_boundaries(const Arena& arena, const UavState& uav, double fov_deg) {
  std::vector<protocol::EdgeDetection> out;
  const double half_width = std::max(0.0, uav.position.z()) * std::tan(hal::deg2rad(fov_deg) / 2);
  const Eigen::Vector2d p = uav.position.head<2>();
  for (const auto& e : arena.edges()) {
    const Eigen::Vector2d a = hal::rotate(e.a - p, -uav.yaw);
    const Eigen::Vector2d b = hal::rotate(e.b - p, -uav.yaw);
    if (!segment_meets_square(a, b, half_width)) continue;
    const Eigen::Vector2d n = hal::rotate(e.inward_normal, -uav.yaw);
    out.push_back({e.signed_distance(p), n.x(), n.y()});
    if (out.size() == protocol::kMaxEdges) break;
  }
  return out;
}

std::vector<protocol::Vec3> detect_obstacles(const std::vector<UavState>& uavs, std::size_t self,
                                             double range_m, double band_m) {
  std::vector<std::pair<double, protocol::Vec3>> found;
  const auto& me = uavs[self];
  for (std::size_t j = 0; j < uavs.size(); ++j) {
    if (j == self || !uavs[j].alive) continue;
    const Eigen::Vector3d rel = uavs[j].position - me.position;
    const double horizontal = rel.head<2>().norm();
    if (horizontal > range_m || std::abs(rel.z()) > band_m) continue;
    const Eigen::Vector3d b = to_body(rel, me.yaw);
    found.push_back({horizontal, {b.x(), b.y(), b.z()}});
  }
  std::vector<protocol::Vec3> out;
  keep_nearest(found, protocol::kMaxObstacles, out);
  return out;
}

std::vector<protocol::NeighbourObservation> observe_neighbours(const std::vector<UavState>& uavs,
                                                               std::size_t self, double range_m) {
  std::vector<std::pair<double, protocol::NeighbourObservation>> found;
  const auto& me = uavs[self];
  for (std::size_t j = 0; j < uavs.size(); ++j) {
    if (j == self || !uavs[j].alive) continue;
    const Eigen::Vector3d rel = uavs[j].position - me.position;
    const double distance = rel.norm();
    if (distance > range_m) continue;
    const Eigen::Vector3d b = to_body(rel, me.yaw);
    found.push_back({distance, {static_cast<std::int32_t>(j), {b.x(), b.y(), b.z()},
                                hal::wrap_angle(uavs[j].yaw - me.yaw)}});
  }
  std::vector<protocol::NeighbourObservation> out;
  keep_nearest(found, protocol::kMaxNeighbours, out);
  return out;
}

}  // namespace swarmsweep::world
