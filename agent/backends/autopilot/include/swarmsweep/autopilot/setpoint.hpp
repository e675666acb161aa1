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
  double max_accel_m_s2 = 1.0;      // horizontal setpoint changes are ramped at this rate
};

struct Setpoint {
  mavlink::SetPositionTargetLocalNed message;
  bool was_invalid = false;  // the command held a NaN or infinity: this is a hover instead
  bool was_clamped = false;
};

// No motion at all, vertical included (before take-off).
Setpoint still_setpoint();

// Straight down at `speed_m_s` (BODY_NED velocity, no horizontal motion, no turn): a landing of
// the agent's own when the autopilot's land command and land mode were refused.
Setpoint descent_setpoint(double speed_m_s);

// A hover (no horizontal motion, no turn) that holds `target_altitude`.
Setpoint hover_setpoint(double current_altitude, double target_altitude, const SetpointLimits& limits);

Setpoint velocity_setpoint(const protocol::Command& command, double current_altitude, const SetpointLimits& limits);

// The same motion for an autopilot that holds the altitude itself: the body-frame velocity of `sp`
// turned into LOCAL_NED by the vehicle's yaw (clockwise from north), z as a position setpoint in
// the local frame (mask 0x05E3: x, y position, vz and accelerations ignored), the yaw rate kept.
void hold_altitude_in_local_frame(Setpoint& sp, double yaw_ned, double z_ned);

// Ramps the horizontal velocity setpoint towards its target at max_accel_m_s2, so that the
// autopilot sees no step it would overshoot (a real vehicle's velocity loop overshoots a step; the
// sampling rule allows 1 % over the sampling speed). The ramp is in the body frame, where the
// controllers command: they turn on the spot, so the frame does not turn under a moving setpoint.
class AccelerationLimiter {
 public:
  explicit AccelerationLimiter(double max_accel_m_s2) : max_accel_(max_accel_m_s2) {}
  // Limits `sp` in place; `dt_s` is the time since the previous setpoint.
  void apply(Setpoint& sp, double dt_s);
  void reset() { vx_ = vy_ = 0; }

 private:
  double max_accel_;
  double vx_ = 0, vy_ = 0;
};

}  // namespace swarmsweep::autopilot
