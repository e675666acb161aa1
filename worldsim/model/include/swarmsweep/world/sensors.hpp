// The simulated sensors: ground truth turned into what one UAV would perceive, in its body frame.
#pragma once

#include "swarmsweep/protocol/step_data.hpp"
#include "swarmsweep/hal/geometry.hpp"
#include "swarmsweep/world/arena.hpp"
#include "swarmsweep/world/uav_model.hpp"

#include <vector>

namespace swarmsweep::world {

// World-frame vector expressed in the body frame of a UAV with heading `yaw`.
Eigen::Vector3d to_body(const Eigen::Vector3d& world_vector, double yaw);
// The same with the rotation by -yaw computed once: to_body(w, hal::Rotation(-yaw)).
Eigen::Vector3d to_body(const Eigen::Vector3d& world_vector, const hal::Rotation& world_to_body);

// Arena edges inside the downward camera's square footprint (half-width altitude * tan(fov/2)).
std::vector<protocol::EdgeDetection> detect_boundaries(const Arena& arena, const UavState& uav, double fov_deg);
void detect_boundaries(const Arena& arena, const UavState& uav, double fov_deg,
                       std::vector<protocol::EdgeDetection>& out);
// The same with tan(fov / 2) computed once (the world asks for every UAV every step).
void detect_boundaries_tan(const Arena& arena, const UavState& uav, double tan_half_fov,
                           std::vector<protocol::EdgeDetection>& out);
double tan_half_fov(double fov_deg);

// Live UAVs other than `self` within `range_m` horizontally and `band_m` vertically, nearest first,
// at most protocol::kMaxObstacles.
std::vector<protocol::Vec3> detect_obstacles(const std::vector<UavState>& uavs, std::size_t self,
                                             double range_m, double band_m);
// The same into `out` (its storage reused), looking only at `candidates` (a superset of those in
// range, in any order; ties in distance go to the lower id, as in a scan of every UAV), with
// `world_to_body` the rotation by -yaw of `self`'s heading.
void detect_obstacles(const std::vector<UavState>& uavs, std::size_t self, double range_m, double band_m,
                      const std::vector<std::size_t>& candidates, const hal::Rotation& world_to_body,
                      std::vector<protocol::Vec3>& out);

// Live UAVs other than `self` within `range_m` (3-D), nearest first, at most kMaxNeighbours.
std::vector<protocol::NeighbourObservation> observe_neighbours(const std::vector<UavState>& uavs,
                                                               std::size_t self, double range_m);
// The same as detect_obstacles' second form.
void observe_neighbours(const std::vector<UavState>& uavs, std::size_t self, double range_m,
                        const std::vector<std::size_t>& candidates, const hal::Rotation& world_to_body,
                        std::vector<protocol::NeighbourObservation>& out);

// 0, 1, ..., n - 1: every UAV a candidate (brute force).
std::vector<std::size_t> all_ids(std::size_t n);

}  // namespace swarmsweep::world
