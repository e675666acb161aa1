#include "swarmsweep/world/sensors.hpp"

#include "swarmsweep/world/norm_bound.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace swarmsweep::world {

Eigen::Vector3d to_body(const Eigen::Vector3d& w, double yaw) { return to_body(w, hal::Rotation(-yaw)); }

Eigen::Vector3d to_body(const Eigen::Vector3d& w, const hal::Rotation& world_to_body) {
  const Eigen::Vector2d h = world_to_body(w.head<2>());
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

struct Found {
  double distance;
  std::size_t id;
};

// The `cap` nearest, nearest first, ties by id: the order a stable sort by distance of an
// id-ordered list gives, whatever order `found` came in. By insertion: the world lists last step's
// neighbours first, nearest first, so the list mostly comes sorted (a few dozen entries).
void keep_nearest(std::vector<Found>& found, std::size_t cap) {
  const auto nearer = [](const Found& x, const Found& y) {
    return x.distance < y.distance || (x.distance == y.distance && x.id < y.id);
  };
  if (found.size() > cap) {
    std::nth_element(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(cap), found.end(), nearer);
    found.resize(cap);
  }
  for (std::size_t k = 1; k < found.size(); ++k) {
    const Found f = found[k];
    std::size_t at = k;
    for (; at > 0 && nearer(f, found[at - 1]); --at) found[at] = found[at - 1];
    found[at] = f;
  }
}

}  // namespace

std::vector<protocol::EdgeDetection> detect_boundaries(const Arena& arena, const UavState& uav, double fov_deg) {
  std::vector<protocol::EdgeDetection> out;
  detect_boundaries(arena, uav, fov_deg, out);
  return out;
}

double tan_half_fov(double fov_deg) { return std::tan(hal::deg2rad(fov_deg) / 2); }

void detect_boundaries(const Arena& arena, const UavState& uav, double fov_deg,
                       std::vector<protocol::EdgeDetection>& out) {
  detect_boundaries_tan(arena, uav, tan_half_fov(fov_deg), out);
}

void detect_boundaries_tan(const Arena& arena, const UavState& uav, double tan_half_fov,
                           std::vector<protocol::EdgeDetection>& out) {
  out.clear();
  const double half_width = std::max(0.0, uav.position.z()) * tan_half_fov;
  // The footprint's corners are half_width * sqrt(2) from its centre: an edge whose line is farther
  // (with a margin far above rounding) cannot meet it, and needs no rotation into the body frame.
  const double reach = half_width * 1.4143 + 1e-9;
  const Eigen::Vector2d p = uav.position.head<2>();
  std::optional<hal::Rotation> to_body;
  for (const auto& e : arena.edges()) {
    if (std::abs(e.signed_distance(p)) > reach) continue;
    if (!to_body) to_body.emplace(-uav.yaw);
    const Eigen::Vector2d a = (*to_body)(e.a - p);
    const Eigen::Vector2d b = (*to_body)(e.b - p);
    if (!segment_meets_square(a, b, half_width)) continue;
    const Eigen::Vector2d n = (*to_body)(e.inward_normal);
    out.push_back({e.signed_distance(p), n.x(), n.y()});
    if (out.size() == protocol::kMaxEdges) break;
  }
}

std::vector<std::size_t> all_ids(std::size_t n) {
  std::vector<std::size_t> ids(n);
  for (std::size_t i = 0; i < n; ++i) ids[i] = i;
  return ids;
}

std::vector<protocol::Vec3> detect_obstacles(const std::vector<UavState>& uavs, std::size_t self,
                                             double range_m, double band_m) {
  std::vector<protocol::Vec3> out;
  detect_obstacles(uavs, self, range_m, band_m, all_ids(uavs.size()), hal::Rotation(-uavs[self].yaw), out);
  return out;
}

void detect_obstacles(const std::vector<UavState>& uavs, std::size_t self, double range_m, double band_m,
                      const std::vector<std::size_t>& candidates, const hal::Rotation& to_me,
                      std::vector<protocol::Vec3>& out) {
  out.clear();
  thread_local std::vector<Found> found;
  found.clear();
  thread_local RememberedBound in_range;
  const NormBound& seen = in_range.of(range_m);
  const auto& me = uavs[self];
  for (const std::size_t j : candidates) {
    if (j == self || !uavs[j].alive) continue;
    const Eigen::Vector3d rel = uavs[j].position - me.position;
    const double horizontal_squared = rel.head<2>().squaredNorm();
    if (!seen.within(horizontal_squared) || std::abs(rel.z()) > band_m) continue;  // a NaN position is not seen
    found.push_back({std::sqrt(horizontal_squared), j});
  }
  keep_nearest(found, protocol::kMaxObstacles);
  for (const auto& f : found) {
    const Eigen::Vector3d b = to_body(uavs[f.id].position - me.position, to_me);
    out.push_back({b.x(), b.y(), b.z()});
  }
}

std::vector<protocol::NeighbourObservation> observe_neighbours(const std::vector<UavState>& uavs,
                                                               std::size_t self, double range_m) {
  std::vector<protocol::NeighbourObservation> out;
  observe_neighbours(uavs, self, range_m, all_ids(uavs.size()), hal::Rotation(-uavs[self].yaw), out);
  return out;
}

void observe_neighbours(const std::vector<UavState>& uavs, std::size_t self, double range_m,
                        const std::vector<std::size_t>& candidates, const hal::Rotation& to_me,
                        std::vector<protocol::NeighbourObservation>& out) {
  out.clear();
  thread_local std::vector<Found> found;
  found.clear();
  const auto& me = uavs[self];
  for (const std::size_t j : candidates) {
    if (j == self || !uavs[j].alive) continue;
    const double distance = (uavs[j].position - me.position).norm();
    if (!(distance <= range_m)) continue;  // a NaN position is not seen
    found.push_back({distance, j});
  }
  keep_nearest(found, protocol::kMaxNeighbours);
  for (const auto& f : found) {
    const auto& other = uavs[f.id];
    const Eigen::Vector3d b = to_body(other.position - me.position, to_me);
    out.push_back({static_cast<std::int32_t>(f.id), {b.x(), b.y(), b.z()}, hal::wrap_angle(other.yaw - me.yaw)});
  }
}

}  // namespace swarmsweep::world
