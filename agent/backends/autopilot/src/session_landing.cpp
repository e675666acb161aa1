// The Landing phase of the autopilot session: the ways down of LandingStage, one after another,
// with setpoints streamed until the autopilot has taken over, then disarmed on the ground.
#include "command_names.hpp"
#include "swarmsweep/autopilot/session.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>

namespace swarmsweep::autopilot {

namespace {
double seconds(SteadyClock::duration d) { return std::chrono::duration<double>(d).count(); }

constexpr double kDisarmAfterTouchdownS = 2.0;  // the autopilot disarms by itself; ask if it has not
}  // namespace

const char* to_string(LandingStage s) {
  switch (s) {
    case LandingStage::Command: return "NAV_LAND";
    case LandingStage::Mode: return "land mode";
    case LandingStage::Descent: return "own descent";
    case LandingStage::ByAutopilot: return "autopilot landing";
  }
  return "?";
}

void Session::enter_landing_stage(LandingStage next, const std::string& why, SteadyClock::time_point now) {
  const bool fallback = next == LandingStage::Mode || next == LandingStage::Descent;
  log_->log(fallback ? spdlog::level::warn : spdlog::level::info, "landing ({}): {}", to_string(next), why);
  landing_stage_ = next;
  landing_stage_since_ = now;
}

bool Session::refused_with(std::uint16_t id, std::uint8_t result) const {
  return pending_ && pending_->command.command == id && pending_->last_result == result;
}

bool Session::refused_for_good(std::uint16_t id) const {
  return refused_with(id, mavlink::kResultUnsupported) || refused_with(id, mavlink::kResultDenied);
}

void Session::send_land_set_mode(SteadyClock::time_point now) {
  if (seconds(now - land_set_mode_sent_) < o_.command_timeout_s) return;
  land_set_mode_sent_ = now;
  mavlink::SetMode m;
  m.target_system = telemetry_.sysid;
  m.base_mode = static_cast<std::uint8_t>(1 | (telemetry_.armed() ? 0x80 : 0));  // custom mode; armed, as MAVSDK sends
  m.custom_mode = o_.profile.land_custom_mode;
  send(m);
}

std::string Session::answer_to(std::uint16_t id) const {
  if (!pending_ || pending_->command.command != id || !pending_->last_result) return "unanswered";
  return fmt::format("{}, result {}", result_name(*pending_->last_result), *pending_->last_result);
}

void Session::hold_while_landing(SteadyClock::time_point now) {
  // hover_setpoint() clamps its target up to min_altitude_m: on the ground it would climb.
  if (hover_altitude_ >= o_.limits.min_altitude_m) send_motion(hover_at(altitude(now)), hover_altitude_, true, now);
  else send_setpoint(still_setpoint(), now);
}

void Session::descend(SteadyClock::time_point now) {
  Setpoint sp = descent_setpoint(o_.limits.max_climb_m_s);
  ramp_.apply(sp, std::clamp(seconds(now - last_setpoint_), 0.0, 0.5));  // from the last horizontal velocity
  send_setpoint(sp, now);
}

void Session::tick_landing(SteadyClock::time_point now) {
  if (!telemetry_.armed()) {
    log_->info("autopilot: landed and disarmed {:.1f} s after landing was asked ({})", seconds(now - phase_since_),
               to_string(landing_stage_));
    const bool gave_up = !failure_.empty();
    enter(Phase::Landed, now);
    if (gave_up) enter(Phase::Failed, now);
    return;
  }
  const auto custom_mode = telemetry_.heartbeat.message.custom_mode;
  if (landing_stage_ != LandingStage::ByAutopilot && o_.profile.in_land_mode(custom_mode)) {
    enter_landing_stage(LandingStage::ByAutopilot,
                        fmt::format("the autopilot is landing (its heartbeat shows {}) {:.1f} s after landing was asked: "
                                    "no more setpoints",
                                    o_.profile.land_mode_name, seconds(now - phase_since_)),
                        now);
  }
  const double in_stage = seconds(now - landing_stage_since_);
  switch (landing_stage_) {
    case LandingStage::Command:
      if (const bool refused = refused_for_good(mavlink::command::kNavLand); refused || in_stage > o_.land_command_timeout_s) {
        enter_landing_stage(
            LandingStage::Mode,
            fmt::format("NAV_LAND {} ({}): asking for the autopilot's {} mode", refused ? "refused" :
                        fmt::format("did not land it within vehicle.land_command_timeout_s = {:g} s", o_.land_command_timeout_s),
                        answer_to(mavlink::command::kNavLand), o_.profile.land_mode_name),
            now);
      }
      break;
    case LandingStage::Mode:
      if (const bool refused = refused_with(mavlink::command::kDoSetMode, mavlink::kResultDenied);
          refused || in_stage > o_.land_mode_timeout_s) {
        enter_landing_stage(
            LandingStage::Descent,
            fmt::format("{} mode {} ({}{}): descending on our own setpoints at {:.2f} m/s in {}", o_.profile.land_mode_name,
                        refused ? "refused" :
                        fmt::format("not shown within vehicle.land_mode_timeout_s = {:g} s", o_.land_mode_timeout_s),
                        answer_to(mavlink::command::kDoSetMode), land_by_set_mode_ ? ", then SET_MODE" : "",
                        o_.limits.max_climb_m_s, control_mode_name()),
            now);
      } else if (!land_by_set_mode_ && refused_with(mavlink::command::kDoSetMode, mavlink::kResultUnsupported)) {
        land_by_set_mode_ = true;
        enter_landing_stage(LandingStage::Mode, "DO_SET_MODE unsupported: asking for the " + o_.profile.land_mode_name +
                                                    " mode with SET_MODE",
                            landing_stage_since_);  // the same stage and time-out
      }
      break;
    case LandingStage::Descent:
      if (in_stage > o_.land_descent_timeout_s) {
        failure_ = fmt::format("still armed {:g} s (vehicle.land_descent_timeout_s) into the agent's own descent, at {:.2f} m",
                               o_.land_descent_timeout_s, altitude(now));
        log_->error("autopilot session: {}", failure_);
        enter(Phase::Failed, now);
        return;
      }
      break;
    case LandingStage::ByAutopilot: break;
  }

  if (landing_stage_ == LandingStage::Descent) descend(now);
  else if (landing_stage_ != LandingStage::ByAutopilot) hold_while_landing(now);

  // One command at a time: on the ground for a while, disarm; else what the stage asks for.
  if (!telemetry_.on_ground(now, kStatusMaxAgeS)) on_ground_since_ = now;
  if (seconds(now - on_ground_since_) > kDisarmAfterTouchdownS) {
    keep_asking(mavlink::command::kComponentArmDisarm, {0, 0, 0, 0, 0, 0, 0}, now);
  } else if (landing_stage_ == LandingStage::Command) {
    keep_asking(mavlink::command::kNavLand, {}, now);
  } else if (landing_stage_ == LandingStage::Mode && land_by_set_mode_) {
    send_land_set_mode(now);
  } else if (landing_stage_ == LandingStage::Mode) {
    keep_asking(mavlink::command::kDoSetMode, {1, o_.profile.land_mode_param2, o_.profile.land_mode_param3, 0, 0, 0, 0}, now);
  } else if (landing_stage_ == LandingStage::Descent && !o_.profile.in_control_mode(custom_mode)) {
    keep_asking(mavlink::command::kDoSetMode, {1, o_.profile.mode_param2, 0, 0, 0, 0, 0}, now);
  }

  if (seconds(now - phase_since_) > o_.land_timeout_s) {
    failure_ = fmt::format("still armed {:g} s (vehicle.land_timeout_s) after landing was asked, at {:.2f} m ({})",
                           o_.land_timeout_s, altitude(now), to_string(landing_stage_));
    log_->error("autopilot session: {}", failure_);
    enter(Phase::Failed, now);
  } else {
    report_wait(fmt::format("{}, at {:.2f} m", to_string(landing_stage_), altitude(now)), now);
  }
}

}  // namespace swarmsweep::autopilot
