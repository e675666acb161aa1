#include "swarmsweep/autopilot/session.hpp"

#include "command_names.hpp"
#include "swarmsweep/autopilot/readiness.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace swarmsweep::autopilot {

namespace {
double seconds(SteadyClock::duration d) { return std::chrono::duration<double>(d).count(); }
}  // namespace

const char* to_string(Phase p) {
  switch (p) {
    case Phase::WaitingForAutopilot: return "waiting for the autopilot";
    case Phase::WaitingForReady: return "waiting until ready";
    case Phase::Streaming: return "streaming setpoints";
    case Phase::SwitchingMode: return "switching mode";
    case Phase::Arming: return "arming";
    case Phase::TakingOff: return "taking off";
    case Phase::Flying: return "flying";
    case Phase::Landing: return "landing";
    case Phase::Landed: return "landed";
    case Phase::Stopped: return "stopped";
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
      parser_(std::move(verifier)),
      streams_(o_.streams, o_.command_timeout_s, log_),
      ramp_(o_.limits.max_accel_m_s2) {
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
      if (const auto ack = mavlink::as<mavlink::CommandAck>(f)) take_ack(*ack, now);
      else if (const auto text = mavlink::as<mavlink::StatusText>(f)) take_status_text(*text);
    });
    if (link_->datagrams()) parser_.discard_partial();
    if (from_autopilot) link_->confirm_sender();
    timeout = std::chrono::milliseconds(0);  // then take whatever else is already there
  }
}

void Session::receive_until(SteadyClock::time_point until) {
  using std::chrono::milliseconds;
  auto now = SteadyClock::now();
  do {
    const auto left = std::chrono::ceil<milliseconds>(until - now);  // not 0 ms, a busy loop, for the last one
    receive(std::clamp(left, milliseconds(0), milliseconds(20)));
    now = SteadyClock::now();
  } while (now < until);
}

double Session::altitude(SteadyClock::time_point now) const {
  return altitude_above_ground(telemetry_, now, o_.telemetry_max_age_s, ground_z_).value_or(NAN);
}

hal::FlightState Session::flight_state(SteadyClock::time_point now) const {
  return autopilot::flight_state(telemetry_, now, o_.telemetry_max_age_s, ground_z_);
}

void Session::send_motion(Setpoint sp, double target_altitude, bool ramp, SteadyClock::time_point now) {
  const double dt = std::clamp(seconds(now - last_setpoint_), 0.0, 0.5);
  if (ramp) ramp_.apply(sp, dt);
  if (ground_z_ && telemetry_.attitude.fresh(now, o_.telemetry_max_age_s)) {
    const double target_z = *ground_z_ - std::clamp(target_altitude, o_.limits.min_altitude_m, o_.limits.max_altitude_m);
    const double step = o_.limits.max_climb_m_s * dt;
    z_setpoint_ += std::clamp(target_z - z_setpoint_, -step, step);
    hold_altitude_in_local_frame(sp, telemetry_.attitude.message.yaw, z_setpoint_);
  }
  send_setpoint(sp, now);
}

bool Session::finished() const {
  switch (phase_) {
    case Phase::Failed:
    case Phase::Landed:
    case Phase::Stopped: return true;
    case Phase::LinkLost:
    case Phase::PilotTookOver: return stop_requested_;
    default: return false;
  }
}

void Session::enter(Phase next, SteadyClock::time_point now) {
  log_->info("autopilot session: {} -> {}", to_string(phase_), to_string(next));
  phase_ = next;
  phase_since_ = now;
  last_report_ = now;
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
  last_setpoint_ = now;
}

Setpoint Session::hover_at(double altitude_now) const {
  return std::isfinite(altitude_now) ? hover_setpoint(altitude_now, hover_altitude_, o_.limits) : still_setpoint();
}

void Session::hover(SteadyClock::time_point now) { send_setpoint(hover_at(altitude(now)), now); }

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

void Session::keep_asking(std::uint16_t id, std::array<float, 7> params, SteadyClock::time_point now) {
  if (!pending_ || pending_->command.command != id || pending_->command.param != params) {
    command(id, params, now);
    return;
  }
  if (pending_->accepted || seconds(now - pending_->sent_at) < o_.command_timeout_s) return;
  ++pending_->attempts;
  pending_->sent_at = now;
  pending_->command.confirmation = static_cast<std::uint8_t>(std::min(pending_->attempts - 1, 255));
  if (!pending_->refused_last) log_->info("autopilot: no answer to {}: sending it again", command_name(id));
  send(pending_->command);
}

void Session::take_ack(const mavlink::CommandAck& ack, SteadyClock::time_point now) {
  // On a link shared with a ground station, answers to its commands are not ours (0: anyone's).
  if ((ack.target_system != 0 && ack.target_system != o_.own_sysid) ||
      (ack.target_component != 0 && ack.target_component != o_.own_compid)) {
    return;
  }
  if (ack.command == mavlink::command::kSetMessageInterval) {
    streams_.take_ack(ack.result, now);
    return;
  }
  if (!pending_ || ack.command != pending_->command.command) return;
  pending_->last_result = ack.result;
  if (ack.result == mavlink::kResultAccepted || ack.result == mavlink::kResultInProgress) {
    pending_->refused_last = false;
    pending_->accepted = ack.result == mavlink::kResultAccepted;
    return;  // the state the command asks for shows in the telemetry; until then it may be resent
  }
  pending_->refused_last = true;
  const bool for_good = ack.result == mavlink::kResultUnsupported || ack.result == mavlink::kResultDenied;
  if (phase_ == Phase::Landing && for_good) return;  // not asked again: the landing's next stage says so
  // Refusals repeat while the autopilot is not ready: say the first and then every tenth.
  if (pending_->attempts == 1 || pending_->attempts % 10 == 0) {
    log_->warn("autopilot refused {} ({}, result {}), attempt {}: asking again every {:.1f} s", command_name(ack.command),
               result_name(ack.result), ack.result, pending_->attempts, o_.command_timeout_s);
  }
}

void Session::take_status_text(const mavlink::StatusText& m) {
  const std::string text = mavlink::text_of(m);
  // MAV_SEVERITY 0-4 are emergency .. warning: such a text says why the autopilot refuses, and is
  // quoted in a time-out's error rather than the start-up news that may follow it.
  const bool warning = m.severity <= 4;
  if (warning || !last_text_was_warning_) last_status_text_ = text;
  last_text_was_warning_ = last_text_was_warning_ || warning;
  log_->log(warning ? spdlog::level::warn : spdlog::level::info, "autopilot says: {}", text);
}

std::string Session::autopilot_said() const {
  if (last_status_text_.empty()) return "";
  return fmt::format(" (autopilot's last {}: \"{}\")", last_text_was_warning_ ? "warning" : "message", last_status_text_);
}

void Session::report_wait(const std::string& what, SteadyClock::time_point now) {
  if (seconds(now - last_report_) < o_.status_every_s) return;
  last_report_ = now;
  log_->info("autopilot session: {} for {:.0f} s: {}{}", to_string(phase_), seconds(now - phase_since_), what,
             autopilot_said());
}

bool Session::out_of_time(SteadyClock::time_point since, double limit_s, const std::string& what,
                          SteadyClock::time_point now) {
  if (seconds(now - since) <= limit_s) return false;
  give_up(what + autopilot_said(), now);
  return true;
}

void Session::give_up(const std::string& reason, SteadyClock::time_point now) {
  failure_ = reason;
  if (telemetry_.armed()) {
    log_->error("autopilot session: {}: landing", reason);
    start_landing(now);
    return;
  }
  log_->error("autopilot session: {}", reason);
  enter(Phase::Failed, now);
}

void Session::start_landing(SteadyClock::time_point now) {
  enter(Phase::Landing, now);
  on_ground_since_ = now;
  hover_altitude_ = std::isfinite(last_altitude_) ? last_altitude_ : 0.0;
  enter_landing_stage(LandingStage::Command,
                      fmt::format("asking the autopilot to land (NAV_LAND), holding {:.2f} m meanwhile", hover_altitude_), now);
  command(mavlink::command::kNavLand, {}, now);
}

void Session::request_stop(SteadyClock::time_point now) {
  if (stop_requested_) return;
  stop_requested_ = true;
  switch (phase_) {
    case Phase::WaitingForAutopilot:
    case Phase::WaitingForReady:
    case Phase::Streaming:
    case Phase::SwitchingMode:
    case Phase::Arming:
      if (telemetry_.armed()) start_landing(now);
      else enter(Phase::Stopped, now);
      break;
    case Phase::TakingOff:
    case Phase::Flying:
      if (o_.on_stop == OnStop::Land) {
        log_->info("stopped in flight: landing");
        start_landing(now);
      } else {
        hover_altitude_ = std::isfinite(last_altitude_) ? last_altitude_ : o_.takeoff_altitude_m;
        hover(now);
        log_->warn("stopped in flight with on_stop: hover: no more setpoints, the autopilot's own failsafe takes over");
        enter(Phase::Stopped, now);
      }
      break;
    default: break;  // landing goes on; after a fault or a takeover there is nothing to command
  }
}

void Session::drive_streams(SteadyClock::time_point now) {
  if (auto request = streams_.due(telemetry_, now)) {
    request->target_system = telemetry_.sysid;
    request->target_component = telemetry_.compid;
    send(*request);
  }
}

Phase Session::tick(const protocol::Command* controller_command, SteadyClock::time_point now) {
  send_heartbeat(now);
  if (const double alt = altitude(now); std::isfinite(alt)) last_altitude_ = alt;
  const auto& hb = telemetry_.heartbeat;
  const bool found = hb.at.has_value();
  if (telemetry_.armed()) was_airborne_ = true;
  const bool commanding = found && !finished() && phase_ != Phase::LinkLost && phase_ != Phase::PilotTookOver;
  if (commanding && seconds(now - *hb.at) > o_.heartbeat_timeout_s) {
    // Hold the last altitude we knew (telemetry is stale by now), never climb to the take-off height.
    hover_altitude_ = std::isfinite(last_altitude_) ? last_altitude_ : 0.0;
    log_->error("autopilot heartbeat lost for {:.1f} s while {}: controller stopped, {}", seconds(now - *hb.at),
                to_string(phase_), o_.on_link_lost == OnLinkLost::Land ? "landing" : "hovering");
    enter(Phase::LinkLost, now);
    if (o_.on_link_lost == OnLinkLost::Land) command(mavlink::command::kNavLand, {}, now);
  }
  if (found && !finished()) drive_streams(now);
  // The local z on the ground, averaged over about a second (PX4's jitters by tenths of a metre):
  // the zero of the altitude for an autopilot that holds the altitude itself.
  if (!telemetry_.armed() && !was_airborne_ && telemetry_.local_position.fresh(now, o_.telemetry_max_age_s)) {
    const double z = telemetry_.local_position.message.z;
    ground_z_average_ = ground_z_average_ ? *ground_z_average_ + 0.1 * (z - *ground_z_average_) : z;
  }
  const bool in_control = found && o_.profile.in_control_mode(hb.message.custom_mode);
  const auto control_lost = [&] {
    log_->warn("autopilot left {} (custom mode {:#x}) while {}: a pilot took over, no more setpoints", control_mode_name(),
               hb.message.custom_mode, to_string(phase_));
    enter(Phase::PilotTookOver, now);
  };
  // Readiness, the mode change and arming together must end within ready_timeout_s.
  const auto past_ready_deadline = [&] {
    return out_of_time(found_at_, o_.ready_timeout_s,
                       fmt::format("not armed in {} within vehicle.ready_timeout_s = {:g} s of finding the autopilot",
                                   control_mode_name(), o_.ready_timeout_s),
                       now);
  };
  switch (phase_) {
    case Phase::WaitingForAutopilot:
      if (found) {
        found_at_ = now;
        log_->info("autopilot found: system {} component {} ({} profile) after {:.1f} s", telemetry_.sysid,
                   telemetry_.compid, o_.profile.name, seconds(now - started_));
        enter(Phase::WaitingForReady, now);
      } else if (!out_of_time(started_, o_.connect_timeout_s,
                              fmt::format("no autopilot heartbeat on {} within vehicle.connect_timeout_s = {:g} s",
                                          link_->describe(), o_.connect_timeout_s),
                              now)) {
        report_wait("no heartbeat yet on " + link_->describe(), now);
      }
      break;
    case Phase::WaitingForReady: {
      const auto r = assess_readiness(telemetry_, o_.profile, now, o_.telemetry_max_age_s);
      if (r.ready) {
        log_->info("autopilot ready after {:.1f} s (telemetry: {})", seconds(now - found_at_), streams_.summary());
        enter(o_.profile.stream_before_mode ? Phase::Streaming : Phase::SwitchingMode, now);
      } else if (!out_of_time(found_at_, o_.ready_timeout_s,
                              fmt::format("the autopilot was not ready to arm within vehicle.ready_timeout_s = {:g} s: "
                                          "no {}",
                                          o_.ready_timeout_s, r.waiting_for),
                              now)) {
        report_wait("waiting for " + r.waiting_for, now);
      }
      break;
    }
    case Phase::Streaming:
      send_setpoint(still_setpoint(), now);
      if (seconds(now - phase_since_) >= o_.stream_before_mode_s) enter(Phase::SwitchingMode, now);
      break;
    case Phase::SwitchingMode:
      if (o_.profile.stream_before_mode) send_setpoint(still_setpoint(), now);
      if (in_control) {
        enter(Phase::Arming, now);
      } else if (!past_ready_deadline() &&
                 !out_of_time(phase_since_, o_.mode_timeout_s,
                              fmt::format("the autopilot did not enter {} within vehicle.mode_timeout_s = {:g} s",
                                          control_mode_name(), o_.mode_timeout_s),
                              now)) {
        keep_asking(mavlink::command::kDoSetMode, {1, o_.profile.mode_param2, 0, 0, 0, 0, 0}, now);
        report_wait(fmt::format("asking for {}; the heartbeat shows custom mode {:#x}", control_mode_name(),
                                hb.message.custom_mode),
                    now);
      }
      break;
    case Phase::Arming:
      if (o_.profile.stream_before_mode) send_setpoint(still_setpoint(), now);
      if (!in_control) {
        control_lost();
      } else if (telemetry_.armed()) {
        log_->info("autopilot armed {:.1f} s after it was found", seconds(now - found_at_));
        if (o_.profile.holds_altitude && ground_z_average_) {
          ground_z_ = ground_z_average_;
          z_setpoint_ = *ground_z_;
        }
        enter(Phase::TakingOff, now);
      } else if (!past_ready_deadline() &&
                 !out_of_time(phase_since_, o_.arm_timeout_s,
                              fmt::format("the autopilot did not arm within vehicle.arm_timeout_s = {:g} s", o_.arm_timeout_s),
                              now)) {
        keep_asking(mavlink::command::kComponentArmDisarm, {1, 0, 0, 0, 0, 0, 0}, now);
        report_wait("asking to arm", now);
      }
      break;
    case Phase::TakingOff: {
      const double alt = altitude(now);
      if (!in_control) {
        control_lost();
        break;
      }
      if (o_.profile.takeoff_by_command) {
        keep_asking(mavlink::command::kNavTakeoff, {0, 0, 0, 0, 0, 0, static_cast<float>(o_.takeoff_altitude_m)}, now);
      } else if (std::isfinite(alt)) {
        send_motion(hover_setpoint(alt, o_.takeoff_altitude_m, o_.limits), o_.takeoff_altitude_m, false, now);
      } else {
        send_setpoint(still_setpoint(), now);
      }
      if (std::isfinite(alt) && std::abs(alt - o_.takeoff_altitude_m) <= o_.takeoff_tolerance_m) {
        log_->info("autopilot: at {:.2f} m {:.1f} s after arming, the controller is in command", alt,
                   seconds(now - phase_since_));
        ramp_.reset();
        last_setpoint_ = now;  // the ramp starts from rest now, not from the last take-off setpoint
        enter(Phase::Flying, now);
      } else {
        out_of_time(phase_since_, o_.takeoff_timeout_s,
                    fmt::format("take-off did not reach {:.2f} m within vehicle.takeoff_timeout_s = {:g} s (at {:.2f} m)",
                                o_.takeoff_altitude_m, o_.takeoff_timeout_s, alt),
                    now);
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
        send_motion(hover_at(alt), hover_altitude_, true, now);
        break;
      }
      Setpoint sp = velocity_setpoint(*controller_command, std::isfinite(alt) ? alt : NAN, o_.limits);
      if (sp.was_invalid && invalid_commands_++ % 50 == 0) {
        log_->error("controller command at step {} is not finite (or no altitude): hovering instead", controller_command->step);
      }
      const double target = sp.was_invalid ? (std::isfinite(alt) ? alt : o_.takeoff_altitude_m) : controller_command->altitude;
      send_motion(sp, target, true, now);
      break;
    }
    case Phase::Landing:
      tick_landing(now);
      break;
    case Phase::LinkLost:
      if (o_.on_link_lost == OnLinkLost::Hover) hover(now);
      else keep_asking(mavlink::command::kNavLand, {}, now);  // until acknowledged
      break;
    case Phase::Landed:
    case Phase::Stopped:
    case Phase::PilotTookOver:
    case Phase::Failed:
      break;
  }
  return phase_;
}

}  // namespace swarmsweep::autopilot
