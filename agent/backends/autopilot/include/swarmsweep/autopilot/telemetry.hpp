// What the autopilot last told us, with when it arrived, and its conversion into the HAL's
// flight state (body frame x forward, y left, z up; yaw counter-clockwise).
#pragma once

#include "swarmsweep/hal/flight_controller.hpp"
#include "swarmsweep/mavlink/frame.hpp"

#include <chrono>
#include <map>
#include <optional>

namespace swarmsweep::autopilot {

using SteadyClock = std::chrono::steady_clock;

// Status reports (SYS_STATUS, EKF_STATUS_REPORT, EXTENDED_SYS_STATE) come at a few hertz: several
// may be missed before they count as absent.
constexpr double kStatusMaxAgeS = 3.0;

template <typename M>
struct Stamped {
  M message{};
  std::optional<SteadyClock::time_point> at;
  bool fresh(SteadyClock::time_point now, double max_age_s) const {
    return at && std::chrono::duration<double>(now - *at).count() <= max_age_s;
  }
};

struct Telemetry {
  std::uint8_t sysid = 0, compid = 0;  // the autopilot, once its first heartbeat arrived
  Stamped<mavlink::Heartbeat> heartbeat;
  Stamped<mavlink::Attitude> attitude;
  Stamped<mavlink::LocalPositionNed> local_position;
  Stamped<mavlink::DistanceSensor> distance;  // downward rangefinder only
  Stamped<mavlink::Altitude> altitude;
  Stamped<mavlink::ExtendedSysState> extended_state;
  Stamped<mavlink::SysStatus> sys_status;
  Stamped<mavlink::EkfStatusReport> ekf_status;
  // When each message id of the autopilot's last arrived (to see a stream stop).
  std::map<std::uint32_t, SteadyClock::time_point> last_seen;

  // Takes one frame from the autopilot (others are ignored). Returns true if it was a heartbeat.
  bool take(const mavlink::Frame& frame, SteadyClock::time_point now);
  bool armed() const { return heartbeat.at && (heartbeat.message.base_mode & 0x80); }
  // A fresh EXTENDED_SYS_STATE says the vehicle is on the ground (MAV_LANDED_STATE_ON_GROUND).
  bool on_ground(SteadyClock::time_point now, double max_age_s) const {
    return extended_state.fresh(now, max_age_s) && extended_state.message.landed_state == 1;
  }
};

// Altitude above ground. With `ground_z` (the local position's z on the ground, for an autopilot
// that holds the altitude itself in its local frame): ground_z - z. Otherwise the downward
// rangefinder if fresh, else ALTITUDE's bottom clearance or relative altitude, else -z of the
// local position. Nothing if none is fresh.
std::optional<double> altitude_above_ground(const Telemetry& t, SteadyClock::time_point now, double max_age_s,
                                            std::optional<double> ground_z = std::nullopt);

// The HAL's view of the vehicle (NED and clockwise yaw turned into body FLU and counter-clockwise).
hal::FlightState flight_state(const Telemetry& t, SteadyClock::time_point now, double max_age_s,
                              std::optional<double> ground_z = std::nullopt);

}  // namespace swarmsweep::autopilot
