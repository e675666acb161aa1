#pragma once

#include "swarmsweep/config/scenario.hpp"

#include <Eigen/Core>

namespace swarmsweep::world {

struct UavState {
  Eigen::Vector3d position{0, 0, 0};  // world frame, m
  Eigen::Vector3d velocity{0, 0, 0};  // world frame, m/s
  double yaw = 0;                     // world frame, rad, 0 = +x, ccw
  double yaw_rate = 0;
  bool alive = true;
};

struct UavSetpoint {
  double body_vx = 0, body_vy = 0, yaw_rate = 0, altitude = 0;
};

// Point-mass step of dt: horizontal velocity tracks the body-frame setpoint with bounded
// acceleration, altitude tracks its target with a bounded climb rate, yaw follows the commanded
// rate up to its bound.
void integrate(UavState& s, const UavSetpoint& sp, const config::UavLimits& limits, double dt);

}  // namespace swarmsweep::world
