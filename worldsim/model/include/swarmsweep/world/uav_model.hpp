#pragma once

#include "swarmsweep/config/scenario.hpp"

#include "swarmsweep/hal/geometry.hpp"
#include "swarmsweep/world/norm_bound.hpp"

#include <Eigen/Core>

#include <cstdint>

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

// The bounds of one integration step of dt, worked out once per run.
struct StepLimits {
  StepLimits(const config::UavLimits& limits, double dt);
  double dt, max_yaw_rate, max_speed, max_dv, max_climb;
  NormBound speed, dv;  // max_speed and max_dv, on squared norms
};

// Point-mass step of dt: horizontal velocity tracks the body-frame setpoint with bounded
// acceleration, altitude tracks its target with a bounded climb rate, yaw follows the commanded
// rate up to its bound.
void integrate(UavState& s, const UavSetpoint& sp, const config::UavLimits& limits, double dt);

// The heading's rotation of the last yaw seen: a UAV that is not turning reuses it (recomputed
// whenever the yaw's bits change, so the result is the same as without it).
class HeadingCache {
 public:
  const hal::Rotation& of(double yaw);

 private:
  std::uint64_t bits_ = ~std::uint64_t{0};  // a NaN's bits: no yaw seen yet
  hal::Rotation rotation_{0};
};
void integrate(UavState& s, const UavSetpoint& sp, const StepLimits& limits, HeadingCache& heading);

}  // namespace swarmsweep::world
