#include "swarmsweep/autopilot/profile.hpp"

#include <stdexcept>

namespace swarmsweep::autopilot {

AutopilotProfile px4_profile() {
  AutopilotProfile p;
  p.name = "px4";
  p.mode_param2 = 6;
  p.stream_before_mode = true;
  p.takeoff_by_command = false;
  p.holds_altitude = true;
  p.control_mode_of = [](std::uint32_t custom) { return (custom >> 16) & 0xFFu; };
  p.control_mode = 6;
  p.land_mode_param2 = 4;
  p.land_mode_param3 = 6;
  p.land_custom_mode = (4u << 16) | (6u << 24);
  p.is_land_mode = [](std::uint32_t custom) { return ((custom >> 16) & 0xFFu) == 4 && (custom >> 24) == 6; };
  p.land_mode_name = "AUTO.LAND";
  return p;
}

AutopilotProfile ardupilot_profile() {
  AutopilotProfile p;
  p.name = "ardupilot";
  p.mode_param2 = 4;
  p.stream_before_mode = false;
  p.takeoff_by_command = true;
  p.needs_ekf_position = true;
  p.control_mode_of = [](std::uint32_t custom) { return custom; };
  p.control_mode = 4;
  p.land_mode_param2 = 9;
  p.land_custom_mode = 9;
  p.is_land_mode = [](std::uint32_t custom) { return custom == 9; };
  p.land_mode_name = "LAND";
  return p;
}

AutopilotProfile profile_named(const std::string& name) {
  if (name == "px4") return px4_profile();
  if (name == "ardupilot") return ardupilot_profile();
  throw std::invalid_argument("unknown autopilot '" + name + "' (px4 or ardupilot)");
}

}  // namespace swarmsweep::autopilot
