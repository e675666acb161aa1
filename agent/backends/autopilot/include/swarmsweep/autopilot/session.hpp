// One companion computer's session with its autopilot over MAVLink: find it, take control
// (setpoint stream, offboard/guided, arm, take off), pass the controller's commands on as
// setpoints, and handle the faults: a silent autopilot, a pilot taking over, a refused command.
#pragma once

#include "swarmsweep/autopilot/profile.hpp"
#include "swarmsweep/autopilot/setpoint.hpp"
#include "swarmsweep/autopilot/telemetry.hpp"
#include "swarmsweep/mavlink/link.hpp"

#include <spdlog/logger.h>

#include <cmath>
#include <memory>
#include <optional>

namespace swarmsweep::autopilot {

enum class Phase {
  WaitingForAutopilot,
  Streaming,      // PX4: hover setpoints before asking for offboard
  SwitchingMode,
  Arming,
  TakingOff,
  Flying,         // the controller is in command
  LinkLost,       // fault: heartbeat lost; hovering or landing, controller stopped
  PilotTookOver,  // fault: the autopilot left offboard/guided; we no longer command
  Failed,         // a command was refused too often
};
const char* to_string(Phase p);

enum class OnLinkLost { Hover, Land };

struct SessionOptions {
  AutopilotProfile profile;
  SetpointLimits limits;
  double takeoff_altitude_m = 1.5;
  double takeoff_tolerance_m = 0.1;
  double heartbeat_timeout_s = 1.5;  // autopilot heartbeat unheard this long: LinkLost
  double telemetry_max_age_s = 0.5;
  double stream_before_mode_s = 1.0;
  double command_timeout_s = 1.0;    // resend an unanswered command after this
  int command_attempts = 3;          // a command refused or unanswered this often: Failed
  OnLinkLost on_link_lost = OnLinkLost::Hover;
  std::uint8_t own_sysid = 1, own_compid = 191;  // MAV_COMP_ID_ONBOARD_COMPUTER
};

class Session {
 public:
  Session(std::unique_ptr<mavlink::Link> link, SessionOptions options, std::shared_ptr<spdlog::logger> log,
          std::optional<mavlink::Signer> signer = std::nullopt, std::optional<mavlink::Verifier> verifier = std::nullopt);

  // Reads what the autopilot sent, waiting up to `wait` for the first bytes.
  void receive(std::chrono::milliseconds wait);
  // One control step: advances the state machine and sends this step's messages. `command` is
  // the controller's output when it ran this step (only while Flying).
  Phase tick(const protocol::Command* command, SteadyClock::time_point now = SteadyClock::now());

  Phase phase() const { return phase_; }
  bool controller_may_run() const { return phase_ == Phase::Flying; }
  bool faulted() const { return phase_ == Phase::LinkLost || phase_ == Phase::PilotTookOver || phase_ == Phase::Failed; }
  hal::FlightState flight_state(SteadyClock::time_point now = SteadyClock::now()) const;
  const Telemetry& telemetry() const { return telemetry_; }
  const mavlink::ParserStats& parser_stats() const { return parser_.stats(); }

 private:
  struct PendingCommand {
    mavlink::CommandLong command;
    int attempts = 0;
    SteadyClock::time_point sent_at{};
    bool refused_last = false;
    bool accepted = false;  // acknowledged: not resent (its effect shows in the telemetry)
  };

  template <typename M>
  void send(const M& message) {
    link_->send(encoder_.encode(message));
  }
  void enter(Phase next, SteadyClock::time_point now);
  void send_heartbeat(SteadyClock::time_point now);
  void send_setpoint(const Setpoint& sp, SteadyClock::time_point now);
  void hover(SteadyClock::time_point now);
  void command(std::uint16_t id, std::array<float, 7> params, SteadyClock::time_point now);
  // Resends the pending command when due; false once it has failed for good.
  bool drive_command(SteadyClock::time_point now);
  void take_ack(const mavlink::CommandAck& ack);
  double altitude(SteadyClock::time_point now) const;

  std::unique_ptr<mavlink::Link> link_;
  SessionOptions o_;
  std::shared_ptr<spdlog::logger> log_;
  mavlink::Encoder encoder_;
  mavlink::Parser parser_;
  Telemetry telemetry_;
  Phase phase_ = Phase::WaitingForAutopilot;
  SteadyClock::time_point started_ = SteadyClock::now(), phase_since_{}, last_heartbeat_sent_{};
  std::optional<PendingCommand> pending_;
  double hover_altitude_ = 0;  // altitude held after a fault
  double last_altitude_ = NAN;  // the last fresh altitude, however old now
  std::uint64_t invalid_commands_ = 0;
};

}  // namespace swarmsweep::autopilot
