// The simulated sensors: ground truth turned into what one UAV would perceive, in its body frame.
#pragma once

#include "swarmsweep/protocol/step_data.hpp"
#include "swarmsweep/world/arena.hpp"
#include "swarmsweep/world/uav_model.hpp"

#include <vector>

namespace swarmsweep::world {

// World-frame vector expressed in the body frame of a UAV with heading `yaw`.
Eigen::Vector3d to_body(const Eigen::Vector3d& world_vector, double yaw);

// Arena edges inside the downward camera's square footprint (half-width altitude * tan(fov/2)).
std::vector<protocol::EdgeDetection> detect_boundaries(const Arena& arena, const UavState& uav, double fov_deg);

// Live UAVs other than `self` within `range_m` horizontally and `band_m` vertically, nearest first,
// at most protocol::kMaxObstacles.
std::vector<protocol::Vec3> detect_obstacles(const std::vector<UavState>& uavs, std::size_t self,
                                             double range_m, double band_m);

// Live UAVs other than `self` within `range_m` (3-D), nearest first, at most kMaxNeighbours.
std::vector<protocol::NeighbourObservation> observe_neighbours(const std::vector<UavState>& uavs,
                                                               std::size_t self, double range_m);

}  // namespace swarmsweep::world
