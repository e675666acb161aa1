// A controller's command turned into the autopilot's velocity setpoint: body-frame velocity and
// yaw rate (MAVLink BODY_NED: x forward, y right, z down, yaw rate clockwise), the altitude held
// through vz, every value clamped to the configured limits, and a non-finite command made a hover.
#pragma once

#include "swarmsweep/mavlink/messages.hpp"
#include "swarmsweep/protocol/step_data.hpp"

namespace swarmsweep::autopilot {

struct SetpointLimits {
  double max_speed_m_s = 1.5;       // horizontal
  double max_climb_m_s = 0.5;
  double max_yaw_rate_deg_s = 90;
  double altitude_gain = 1.0;       // 1/s: vz = gain * altitude error
  double min_altitude_m = 0.5;      // commanded altitudes are clamped into this band
  double max_altitude_m = 10;
};

struct Setpoint {
  mavlink::SetPositionTargetLocalNed message;
  bool was_invalid = false;  // the command held a NaN or infinity: this is a hover instead
  bool was_clamped = false;
};

// No motion at all, vertical included (before take-off).
Setpoint still_setpoint();

// A hover (no horizontal motion, no turn) that holds `target_altitude`.
Setpoint hover_setpoint(double current_altitude, double target_altitude, const SetpointLimits& limits);

Setpoint velocity_setpoint(const protocol::Command& command, double current_altitude, const SetpointLimits& limits);

}  // namespace swarmsweep::autopilot
