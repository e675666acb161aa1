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

void integrate(UavState& s, const UavSetpoint& sp, const config::UavLimits& limits, double dt) {
  HeadingCache heading;
  integrate(s, sp, limits, dt, heading);
}

void integrate(UavState& s, const UavSetpoint& sp, const config::UavLimits& limits, double dt, HeadingCache& heading) {
  const double max_rate = hal::deg2rad(limits.max_yaw_rate_deg_s);
  s.yaw_rate = std::clamp(sp.yaw_rate, -max_rate, max_rate);
  s.yaw = hal::wrap_angle(s.yaw + s.yaw_rate * dt);

  Eigen::Vector2d target = heading.of(s.yaw)({sp.body_vx, sp.body_vy});
  const double speed = target.norm();
  if (speed > limits.max_speed_m_s) target *= limits.max_speed_m_s / speed;
  Eigen::Vector2d v = s.velocity.head<2>();
  const Eigen::Vector2d dv = target - v;
  const double max_dv = limits.max_accel_m_s2 * dt;
  const double dv_norm = dv.norm();
  v += dv_norm > max_dv ? Eigen::Vector2d(dv * (max_dv / dv_norm)) : dv;

  const double dz = sp.altitude - s.position.z();
  const double vz = std::clamp(dz / dt, -limits.max_climb_m_s, limits.max_climb_m_s);

  s.velocity = {v.x(), v.y(), vz};
  s.position += s.velocity * dt;
}

}  // namespace swarmsweep::world
