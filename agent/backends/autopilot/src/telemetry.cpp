#include "swarmsweep/autopilot/telemetry.hpp"

#include <cmath>

namespace swarmsweep::autopilot {

namespace {
constexpr std::uint8_t kAutopilotInvalid = 8;      // MAV_AUTOPILOT_INVALID: not a flight controller
constexpr std::uint8_t kOrientationDownward = 25;  // MAV_SENSOR_ROTATION_PITCH_270
}  // namespace

bool Telemetry::take(const mavlink::Frame& f, SteadyClock::time_point now) {
  if (const auto hb = mavlink::as<mavlink::Heartbeat>(f)) {
    if (hb->autopilot == kAutopilotInvalid) return false;  // a ground station or companion, not the autopilot
    if (!heartbeat.at) {
      sysid = f.sysid;
      compid = f.compid;
    }
    if (f.sysid != sysid || f.compid != compid) return false;
    heartbeat = {*hb, now};
    return true;
  }
  if (!heartbeat.at || f.sysid != sysid) return false;
  last_seen[f.msgid] = now;
  if (const auto m = mavlink::as<mavlink::Attitude>(f)) attitude = {*m, now};
  else if (const auto m = mavlink::as<mavlink::LocalPositionNed>(f)) local_position = {*m, now};
  else if (const auto m = mavlink::as<mavlink::DistanceSensor>(f)) {
    // A reading outside the sensor's own range (0 or max: nothing in range) is no altitude.
    const bool in_range = m->max_distance == 0 ||
                          (m->current_distance >= m->min_distance && m->current_distance < m->max_distance);
    if (m->orientation == kOrientationDownward && in_range) distance = {*m, now};
  } else if (const auto m = mavlink::as<mavlink::Altitude>(f)) altitude = {*m, now};
  else if (const auto m = mavlink::as<mavlink::ExtendedSysState>(f)) extended_state = {*m, now};
  else if (const auto m = mavlink::as<mavlink::SysStatus>(f)) sys_status = {*m, now};
  else if (const auto m = mavlink::as<mavlink::EkfStatusReport>(f)) ekf_status = {*m, now};
  return false;
}

std::optional<double> altitude_above_ground(const Telemetry& t, SteadyClock::time_point now, double max_age_s,
                                            std::optional<double> ground_z) {
  if (ground_z) {
    if (!t.local_position.fresh(now, max_age_s)) return std::nullopt;
    return *ground_z - t.local_position.message.z;
  }
  if (t.distance.fresh(now, max_age_s)) return t.distance.message.current_distance / 100.0;
  if (t.altitude.fresh(now, max_age_s)) {
    const auto& a = t.altitude.message;
    return std::isfinite(a.bottom_clearance) && a.bottom_clearance > 0 ? a.bottom_clearance : a.altitude_relative;
  }
  if (t.local_position.fresh(now, max_age_s)) return -t.local_position.message.z;
  return std::nullopt;
}

hal::FlightState flight_state(const Telemetry& t, SteadyClock::time_point now, double max_age_s,
                              std::optional<double> ground_z) {
  hal::FlightState s;
  s.altitude = altitude_above_ground(t, now, max_age_s, ground_z).value_or(0.0);
  const double yaw_ned = t.attitude.message.yaw;  // clockwise from north
  s.yaw = -yaw_ned;
  s.yaw_rate = -t.attitude.message.yawspeed;
  if (t.local_position.fresh(now, max_age_s)) {
    const auto& lp = t.local_position.message;
    const double forward = lp.vx * std::cos(yaw_ned) + lp.vy * std::sin(yaw_ned);
    const double right = -lp.vx * std::sin(yaw_ned) + lp.vy * std::cos(yaw_ned);
    s.body_velocity = {forward, -right, -lp.vz};
  }
  return s;
}

}  // namespace swarmsweep::autopilot
