#include "swarmsweep/world/uav_model.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace swarmsweep::world {

const hal::Rotation& HeadingCache::of(double yaw) {
  std::uint64_t bits;
  std::memcpy(&bits, &yaw, sizeof bits);
  if (bits != bits_) {
    rotation_ = hal::Rotation(yaw);
    bits_ = bits;
  }
  return rotation_;
}

StepLimits::StepLimits(const config::UavLimits& limits, double step_s)
    : dt(step_s),
      max_yaw_rate(hal::deg2rad(limits.max_yaw_rate_deg_s)),
      max_speed(limits.max_speed_m_s),
      max_dv(limits.max_accel_m_s2 * step_s),
      max_climb(limits.max_climb_m_s),
      speed(max_speed),
      dv(max_dv) {}

void integrate(UavState& s, const UavSetpoint& sp, const config::UavLimits& limits, double dt) {
  HeadingCache heading;
  integrate(s, sp, StepLimits(limits, dt), heading);
}

void integrate(UavState& s, const UavSetpoint& sp, const StepLimits& limits, HeadingCache& heading) {
  const double dt = limits.dt;
  s.yaw_rate = std::clamp(sp.yaw_rate, -limits.max_yaw_rate, limits.max_yaw_rate);
  s.yaw = hal::wrap_angle(s.yaw + s.yaw_rate * dt);

  Eigen::Vector2d target = heading.of(s.yaw)({sp.body_vx, sp.body_vy});
  const double speed_squared = target.squaredNorm();
  if (limits.speed.exceeds(speed_squared)) target *= limits.max_speed / std::sqrt(speed_squared);
  Eigen::Vector2d v = s.velocity.head<2>();
  const Eigen::Vector2d dv = target - v;
  const double dv_squared = dv.squaredNorm();
  v += limits.dv.exceeds(dv_squared) ? Eigen::Vector2d(dv * (limits.max_dv / std::sqrt(dv_squared))) : dv;

  const double dz = sp.altitude - s.position.z();
  const double vz = std::clamp(dz / dt, -limits.max_climb, limits.max_climb);

  s.velocity = {v.x(), v.y(), vz};
  s.position += s.velocity * dt;
}

}  // namespace swarmsweep::world
