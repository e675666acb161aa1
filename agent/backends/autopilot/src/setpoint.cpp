#include "swarmsweep/autopilot/setpoint.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarmsweep::autopilot {

namespace {
double clamp_flag(double v, double lo, double hi, bool& clamped) {
  const double out = std::clamp(v, lo, hi);
  clamped = clamped || out != v;
  return out;
}

Setpoint make(double forward, double left, double yaw_rate_ccw, double current_altitude, double target_altitude,
              const SetpointLimits& l) {
  Setpoint sp;
  const double speed = std::hypot(forward, left);
  if (speed > l.max_speed_m_s) {
    forward *= l.max_speed_m_s / speed;
    left *= l.max_speed_m_s / speed;
    sp.was_clamped = true;
  }
  const double max_rate = l.max_yaw_rate_deg_s * std::numbers::pi / 180;
  yaw_rate_ccw = clamp_flag(yaw_rate_ccw, -max_rate, max_rate, sp.was_clamped);
  target_altitude = clamp_flag(target_altitude, l.min_altitude_m, l.max_altitude_m, sp.was_clamped);
  bool climb_clamped = false;  // the climb rate is meant to saturate: not a clamped command
  const double climb = clamp_flag(l.altitude_gain * (target_altitude - current_altitude), -l.max_climb_m_s,
                                  l.max_climb_m_s, climb_clamped);
  auto& m = sp.message;
  m.coordinate_frame = mavlink::frame::kBodyNed;
  m.type_mask = mavlink::kMaskVelocityAndYawRate;
  m.vx = static_cast<float>(forward);
  m.vy = static_cast<float>(-left);
  m.vz = static_cast<float>(-climb);
  m.yaw_rate = static_cast<float>(-yaw_rate_ccw);
  return sp;
}
}  // namespace

Setpoint still_setpoint() {
  Setpoint sp;
  sp.message.coordinate_frame = mavlink::frame::kBodyNed;
  sp.message.type_mask = mavlink::kMaskVelocityAndYawRate;
  return sp;
}

Setpoint descent_setpoint(double speed_m_s) {
  Setpoint sp = still_setpoint();
  sp.message.vz = static_cast<float>(speed_m_s);  // NED: positive is down
  return sp;
}

Setpoint hover_setpoint(double current_altitude, double target_altitude, const SetpointLimits& limits) {
  return make(0, 0, 0, current_altitude, target_altitude, limits);
}

Setpoint velocity_setpoint(const protocol::Command& c, double current_altitude, const SetpointLimits& limits) {
  const bool finite = std::isfinite(c.body_vx) && std::isfinite(c.body_vy) && std::isfinite(c.yaw_rate) &&
                      std::isfinite(c.altitude) && std::isfinite(current_altitude);
  if (!finite) {
    Setpoint sp = hover_setpoint(std::isfinite(current_altitude) ? current_altitude : 0,
                                 std::isfinite(current_altitude) ? current_altitude : 0, limits);
    if (!std::isfinite(current_altitude)) sp.message.vz = 0;
    sp.was_invalid = true;
    return sp;
  }
  return make(c.body_vx, c.body_vy, c.yaw_rate, current_altitude, c.altitude, limits);
}

void hold_altitude_in_local_frame(Setpoint& sp, double yaw_ned, double z_ned) {
  auto& m = sp.message;
  const double forward = m.vx, right = m.vy;
  m.coordinate_frame = mavlink::frame::kLocalNed;
  m.type_mask = mavlink::kMaskVelocityXyPositionZYawRate;
  m.vx = static_cast<float>(forward * std::cos(yaw_ned) - right * std::sin(yaw_ned));
  m.vy = static_cast<float>(forward * std::sin(yaw_ned) + right * std::cos(yaw_ned));
  m.vz = 0;
  m.x = m.y = 0;
  m.z = static_cast<float>(z_ned);
}

void AccelerationLimiter::apply(Setpoint& sp, double dt_s) {
  const double step = max_accel_ * std::clamp(dt_s, 0.0, 0.5);
  const double dx = sp.message.vx - vx_, dy = sp.message.vy - vy_;
  const double change = std::hypot(dx, dy);
  const double k = change > step && change > 0 ? step / change : 1.0;
  vx_ += dx * k;
  vy_ += dy * k;
  sp.message.vx = static_cast<float>(vx_);
  sp.message.vy = static_cast<float>(vy_);
}

}  // namespace swarmsweep::autopilot
