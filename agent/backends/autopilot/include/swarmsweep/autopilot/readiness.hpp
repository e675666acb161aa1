// Whether the autopilot is ready to take control, from what it reports: fresh attitude and
// altitude, the pre-arm checks in SYS_STATUS, and for ArduPilot its EKF's position estimate
// (ArduCopter reports healthy pre-arm checks well before GUIDED and arming accept, which also need
// an absolute position).
#pragma once

#include "swarmsweep/autopilot/profile.hpp"
#include "swarmsweep/autopilot/telemetry.hpp"

#include <string>

namespace swarmsweep::autopilot {

struct Readiness {
  bool ready = false;
  std::string waiting_for;  // what is missing, for the log; empty when ready
};

Readiness assess_readiness(const Telemetry& t, const AutopilotProfile& profile, SteadyClock::time_point now,
                           double max_age_s);

}  // namespace swarmsweep::autopilot
