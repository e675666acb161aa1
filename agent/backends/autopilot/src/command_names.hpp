// Names of MAVLink commands and results for the session's log lines.
#pragma once

#include "swarmsweep/mavlink/messages.hpp"

#include <cstdint>

namespace swarmsweep::autopilot {

inline const char* command_name(std::uint16_t id) {
  switch (id) {
    case mavlink::command::kDoSetMode: return "DO_SET_MODE";
    case mavlink::command::kComponentArmDisarm: return "COMPONENT_ARM_DISARM";
    case mavlink::command::kNavTakeoff: return "NAV_TAKEOFF";
    case mavlink::command::kNavLand: return "NAV_LAND";
    case mavlink::command::kSetMessageInterval: return "SET_MESSAGE_INTERVAL";
    default: return "command";
  }
}

inline const char* result_name(std::uint8_t r) {
  switch (r) {
    case mavlink::kResultAccepted: return "accepted";
    case mavlink::kResultTemporarilyRejected: return "temporarily rejected";
    case mavlink::kResultDenied: return "denied";
    case mavlink::kResultUnsupported: return "unsupported";
    case mavlink::kResultFailed: return "failed";
    case mavlink::kResultInProgress: return "in progress";
    default: return "unknown result";
  }
}

}  // namespace swarmsweep::autopilot
