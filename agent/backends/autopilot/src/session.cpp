#include "swarmsweep/autopilot/session.hpp"

#include <array>
#include <cmath>

namespace swarmsweep::autopilot {

namespace {
double seconds(SteadyClock::duration d) { return std::chrono::duration<double>(d).count(); }

const char* command_name(std::uint16_t id) {
  switch (id) {
    case mavlink::command::kDoSetMode: return "DO_SET_MODE";
    case mavlink::command::kComponentArmDisarm: return "COMPONENT_ARM_DISARM";
    case mavlink::command::kNavTakeoff: return "NAV_TAKEOFF";
    case mavlink::command::kNavLand: return "NAV_LAND";
    default: return "command";
  }
}

const char* result_name(std::uint8_t r) {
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
}  // namespace

const char* to_string(Phase p) {
  switch (p) {
    case Phase::WaitingForAutopilot: return "waiting for the autopilot";
    case Phase::Streaming: return "streaming setpoints";
    case Phase::SwitchingMode: return "switching mode";
    case Phase::Arming: return "arming";
    case Phase::TakingOff: return "taking off";
    case Phase::Flying: return "flying";
    case Phase::LinkLost: return "link lost";
    case Phase::PilotTookOver: return "pilot took over";
    case Phase::Failed: return "failed";
  }
  return "?";
}

Session::Session(std::unique_ptr<mavlink::Link> link, SessionOptions options, std::shared_ptr<spdlog::logger> log,
                 std::optional<mavlink::Signer> signer, std::optional<mavlink::Verifier> verifier)
    : link_(std::move(link)),
      o_(std::move(options)),
      log_(std::move(log)),
      encoder_(o_.own_sysid, o_.own_compid, std::move(signer)),
      parser_(std::move(verifier)) {
  phase_since_ = started_;
}

void Session::receive(std::chrono::milliseconds wait) {
  std::array<std::uint8_t, 2048> buffer{};
  auto timeout = wait;
  for (;;) {
    const std::size_t n = link_->receive(buffer, timeout);
    if (n == 0) return;
    const auto now = SteadyClock::now();
    bool from_autopilot = false;
    parser_.feed({buffer.data(), n}, [&](const mavlink::Frame& f) {
      telemetry_.take(f, now);
      if (f.sysid != telemetry_.sysid || f.compid != telemetry_.compid || !telemetry_.heartbeat.at) return;
      from_autopilot = true;
      if (const auto ack = mavlink::as<mavlink::CommandAck>(f)) take_ack(*ack);
    });
    if (from_autopilot) link_->confirm_sender();
    timeout = std::chrono::milliseconds(0);  // then take whatever else is already there
  }
}

double Session::altitude(SteadyClock::time_point now) const {
  return altitude_above_ground(telemetry_, now, o_.telemetry_max_age_s).value_or(NAN);
}

hal::FlightState Session::flight_state(SteadyClock::time_point now) const {
  return autopilot::flight_state(telemetry_, now, o_.telemetry_max_age_s);
}

void Session::enter(Phase next, SteadyClock::time_point now) {
  log_->info("autopilot session: {} -> {}", to_string(phase_), to_string(next));
  phase_ = next;
  phase_since_ = now;
  pending_.reset();
}

void Session::send_heartbeat(SteadyClock::time_point now) {
  if (seconds(now - last_heartbeat_sent_) < 1.0) return;
  last_heartbeat_sent_ = now;
  mavlink::Heartbeat hb;
  hb.type = 18;       // MAV_TYPE_ONBOARD_CONTROLLER
  hb.autopilot = 8;   // MAV_AUTOPILOT_INVALID
  hb.system_status = 4;
  send(hb);
}

void Session::send_setpoint(const Setpoint& sp, SteadyClock::time_point now) {
  auto m = sp.message;
  m.time_boot_ms = static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(now - started_).count());
  m.target_system = telemetry_.sysid;
  m.target_component = telemetry_.compid;
  send(m);
}

void Session::hover(SteadyClock::time_point now) {
  const double alt = altitude(now);
  send_setpoint(std::isfinite(alt) ? hover_setpoint(alt, hover_altitude_, o_.limits) : still_setpoint(), now);
}

void Session::command(std::uint16_t id, std::array<float, 7> params, SteadyClock::time_point now) {
  PendingCommand p;
  p.command.command = id;
  p.command.param = params;
  p.command.target_system = telemetry_.sysid;
  p.command.target_component = telemetry_.compid;
  p.attempts = 1;
  p.sent_at = now;
  send(p.command);
  pending_ = p;
}

bool Session::drive_command(SteadyClock::time_point now) {
  if (!pending_ || pending_->accepted || seconds(now - pending_->sent_at) < o_.command_timeout_s) return true;
  const char* name = command_name(pending_->command.command);
  if (pending_->attempts >= o_.command_attempts) {
    log_->error("autopilot: {} not accepted after {} attempts{}: giving up", name, pending_->attempts,
                pending_->refused_last ? " (refused)" : " (no answer)");
    return false;
  }
  ++pending_->attempts;
  pending_->sent_at = now;
  pending_->command.confirmation = static_cast<std::uint8_t>(pending_->attempts - 1);
  log_->info("autopilot: {} again (attempt {} of {})", name, pending_->attempts, o_.command_attempts);
  send(pending_->command);
  return true;
}

void Session::take_ack(const mavlink::CommandAck& ack) {
  if (!pending_ || ack.command != pending_->command.command) return;
  if (ack.result == mavlink::kResultAccepted || ack.result == mavlink::kResultInProgress) {
    pending_->refused_last = false;
    pending_->accepted = ack.result == mavlink::kResultAccepted;
    return;  // the state the command asks for shows in the telemetry; until then it may be resent
  }
  pending_->refused_last = true;
  log_->warn("autopilot refused {} ({}, result {}), attempt {} of {}", command_name(ack.command), result_name(ack.result),
             ack.result, pending_->attempts, o_.command_attempts);
}

Phase Session::tick(const protocol::Command* controller_command, SteadyClock::time_point now) {
  send_heartbeat(now);
  if (const double alt = altitude(now); std::isfinite(alt)) last_altitude_ = alt;
  const auto& hb = telemetry_.heartbeat;
  const bool found = hb.at.has_value();
  // After a takeover or a failure we no longer command: a silent link then changes nothing.
  const bool commanding = phase_ != Phase::LinkLost && phase_ != Phase::PilotTookOver && phase_ != Phase::Failed;
  if (found && commanding && seconds(now - *hb.at) > o_.heartbeat_timeout_s) {
    // Hold the last altitude we knew (telemetry is stale by now), never climb to the take-off height.
    hover_altitude_ = std::isfinite(last_altitude_) ? last_altitude_ : 0.0;
    log_->error("autopilot heartbeat lost for {:.1f} s while {}: controller stopped, {}", seconds(now - *hb.at),
                to_string(phase_), o_.on_link_lost == OnLinkLost::Land ? "landing" : "hovering");
    enter(Phase::LinkLost, now);
    if (o_.on_link_lost == OnLinkLost::Land) command(mavlink::command::kNavLand, {}, now);
  }
  const bool in_control = found && o_.profile.in_control_mode(hb.message.custom_mode);
  const auto control_lost = [&] {
    log_->warn("autopilot left {} (custom mode {:#x}) while {}: a pilot took over, no more setpoints",
               o_.profile.name == "px4" ? "OFFBOARD" : "GUIDED", hb.message.custom_mode, to_string(phase_));
    enter(Phase::PilotTookOver, now);
  };
  const auto fail_if = [&](bool ok) {
    if (!ok) enter(Phase::Failed, now);
  };
  switch (phase_) {
    case Phase::WaitingForAutopilot:
      if (found) {
        log_->info("autopilot found: system {} component {} ({} profile)", telemetry_.sysid, telemetry_.compid, o_.profile.name);
        enter(o_.profile.stream_before_mode ? Phase::Streaming : Phase::SwitchingMode, now);
      }
      break;
    case Phase::Streaming:
      send_setpoint(still_setpoint(), now);
      if (seconds(now - phase_since_) >= o_.stream_before_mode_s) enter(Phase::SwitchingMode, now);
      break;
    case Phase::SwitchingMode:
      if (o_.profile.stream_before_mode) send_setpoint(still_setpoint(), now);
      if (in_control) enter(Phase::Arming, now);
      else if (!pending_) command(mavlink::command::kDoSetMode, {1, o_.profile.mode_param2, 0, 0, 0, 0, 0}, now);
      else fail_if(drive_command(now));
      break;
    case Phase::Arming:
      if (o_.profile.stream_before_mode) send_setpoint(still_setpoint(), now);
      if (!in_control) control_lost();
      else if (telemetry_.armed()) enter(Phase::TakingOff, now);
      else if (!pending_) command(mavlink::command::kComponentArmDisarm, {1, 0, 0, 0, 0, 0, 0}, now);
      else fail_if(drive_command(now));
      break;
    case Phase::TakingOff: {
      const double alt = altitude(now);
      if (!in_control) {
        control_lost();
        break;
      }
      if (o_.profile.takeoff_by_command) {
        const float target = static_cast<float>(o_.takeoff_altitude_m);
        if (!pending_) command(mavlink::command::kNavTakeoff, {0, 0, 0, 0, 0, 0, target}, now);
        else fail_if(drive_command(now));  // resent only while refused or unanswered
      } else if (std::isfinite(alt)) {
        send_setpoint(hover_setpoint(alt, o_.takeoff_altitude_m, o_.limits), now);
      } else {
        send_setpoint(still_setpoint(), now);
      }
      if (std::isfinite(alt) && std::abs(alt - o_.takeoff_altitude_m) <= o_.takeoff_tolerance_m) {
        log_->info("autopilot: at {:.2f} m, the controller is in command", alt);
        enter(Phase::Flying, now);
      }
      break;
    }
    case Phase::Flying: {
      if (!in_control) {
        control_lost();
        break;
      }
      const double alt = altitude(now);
      if (!controller_command) {
        hover_altitude_ = std::isfinite(alt) ? alt : o_.takeoff_altitude_m;
        hover(now);
        break;
      }
      const Setpoint sp = velocity_setpoint(*controller_command, std::isfinite(alt) ? alt : NAN, o_.limits);
      if (sp.was_invalid && invalid_commands_++ % 50 == 0) {
        log_->error("controller command at step {} is not finite (or no altitude): hovering instead", controller_command->step);
      }
      send_setpoint(sp, now);
      break;
    }
    case Phase::LinkLost:
      if (o_.on_link_lost == OnLinkLost::Hover) hover(now);
      else if (pending_) drive_command(now);  // resend NAV_LAND until acknowledged or out of attempts
      break;
    case Phase::PilotTookOver:
    case Phase::Failed:
      break;
  }
  return phase_;
}

}  // namespace swarmsweep::autopilot
