#include "swarmsweep/autopilot/readiness.hpp"

namespace swarmsweep::autopilot {

Readiness assess_readiness(const Telemetry& t, const AutopilotProfile& profile, SteadyClock::time_point now,
                           double max_age_s) {
  std::string missing;
  const auto need = [&](bool ok, const char* what) {
    if (ok) return;
    missing += missing.empty() ? "" : ", ";
    missing += what;
  };
  need(t.attitude.fresh(now, max_age_s), "attitude telemetry");
  need(altitude_above_ground(t, now, max_age_s).has_value(), "altitude telemetry");
  need(t.sys_status.fresh(now, kStatusMaxAgeS), "SYS_STATUS");
  if (t.sys_status.at) {
    need(t.sys_status.message.sensors_health & mavlink::kSensorPrearmCheck, "pre-arm checks to pass");
  }
  if (profile.needs_ekf_position) {
    const auto flags = t.ekf_status.message.flags;
    need(t.ekf_status.fresh(now, kStatusMaxAgeS), "EKF_STATUS_REPORT");
    need(t.ekf_status.at && (flags & (mavlink::ekf::kPosHorizAbs | mavlink::ekf::kPredPosHorizAbs)) &&
             !(flags & mavlink::ekf::kConstPosMode),
         "an absolute position estimate (EKF)");
  }
  return {missing.empty(), missing};
}

}  // namespace swarmsweep::autopilot
