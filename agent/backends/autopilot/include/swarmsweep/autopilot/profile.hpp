// How one autopilot family is driven from a companion computer (REFERENCE.md, MAVLink).
#pragma once

#include <cstdint>
#include <string>

namespace swarmsweep::autopilot {

struct AutopilotProfile {
  std::string name;
  float mode_param2 = 0;           // DO_SET_MODE param2: the custom mode to ask for
  bool stream_before_mode = false;  // PX4: offboard is accepted only after a setpoint stream
  bool takeoff_by_command = false;  // ArduPilot: NAV_TAKEOFF; PX4: climb through the setpoints
  bool needs_ekf_position = false;
  // PX4: z is sent as a local-frame position setpoint and held by the autopilot's own loop (mixed
  // position / velocity axes); ArduPilot takes position and velocity only together, so it gets vz.
  bool holds_altitude = false;  // ArduPilot: GUIDED and arming wait for the EKF's absolute position
  std::uint32_t (*control_mode_of)(std::uint32_t custom_mode) = nullptr;
  std::uint32_t control_mode = 0;   // the value control_mode_of() gives in offboard / guided
  // The autopilot's own land mode (a landing's second way down): DO_SET_MODE param2 and param3,
  // SET_MODE's custom_mode, and how its heartbeat shows it.
  float land_mode_param2 = 0, land_mode_param3 = 0;
  std::uint32_t land_custom_mode = 0;
  bool (*is_land_mode)(std::uint32_t custom_mode) = nullptr;
  std::string land_mode_name;

  bool in_control_mode(std::uint32_t custom_mode) const { return control_mode_of(custom_mode) == control_mode; }
  bool in_land_mode(std::uint32_t custom_mode) const { return is_land_mode(custom_mode); }
};

// PX4: OFFBOARD is main mode 6, in bits 16-23 of the heartbeat's custom_mode; AUTO.LAND is main
// mode 4 with sub mode 6 (bits 24-31).
AutopilotProfile px4_profile();
// ArduPilot Copter: GUIDED is mode 4, LAND mode 9, the heartbeat's custom_mode itself.
AutopilotProfile ardupilot_profile();
// "px4" or "ardupilot"; throws std::invalid_argument otherwise.
AutopilotProfile profile_named(const std::string& name);

}  // namespace swarmsweep::autopilot
