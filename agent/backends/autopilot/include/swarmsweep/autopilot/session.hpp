// One companion computer's session with its autopilot over MAVLink: find it, ask for its
// telemetry, wait until it is ready, take control (setpoint stream, offboard/guided, arm, take
// off), pass the controller's commands on as setpoints, land when stopped, and handle the faults:
// a silent autopilot, a pilot taking over, a phase that does not end in time. Once the vehicle is
// armed, every way of giving up lands it.
#pragma once

#include "swarmsweep/autopilot/profile.hpp"
#include "swarmsweep/autopilot/setpoint.hpp"
#include "swarmsweep/autopilot/streams.hpp"
#include "swarmsweep/autopilot/telemetry.hpp"
#include "swarmsweep/mavlink/link.hpp"

#include <spdlog/logger.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarmsweep::autopilot {

enum class Phase {
  WaitingForAutopilot,
  WaitingForReady,  // telemetry asked for; pre-arm checks, position estimate
  Streaming,        // PX4: still setpoints before asking for offboard
  SwitchingMode,
  Arming,
  TakingOff,
  Flying,         // the controller is in command
  Landing,        // stopped or given up in the air: landing, then disarmed
  Landed,         // disarmed on the ground after our landing
  Stopped,        // stopped with the vehicle left as it was (on the ground, or hovering by on_stop)
  LinkLost,       // fault: heartbeat lost; hovering or landing, controller stopped
  PilotTookOver,  // fault: the autopilot left offboard/guided after we had it; we no longer command
  Failed,         // a phase did not end in time (the reason is failure())
};
const char* to_string(Phase p);

// The way down a landing is on (Session::landing_stage()).
enum class LandingStage {
  Command,      // NAV_LAND asked; setpoints hold the altitude meanwhile
  Mode,         // the autopilot's land mode asked (DO_SET_MODE, or SET_MODE where that is
                // unsupported); setpoints hold the altitude
  Descent,      // the agent's own descent on velocity setpoints, in offboard / guided
  ByAutopilot,  // the heartbeat shows the land mode: the autopilot lands, no more setpoints
};
const char* to_string(LandingStage s);

enum class OnLinkLost { Hover, Land };
enum class OnStop { Land, Hover };

struct SessionOptions {
  AutopilotProfile profile;
  SetpointLimits limits;
  std::vector<StreamRate> streams;  // telemetry asked for with SET_MESSAGE_INTERVAL
  double takeoff_altitude_m = 1.5;
  double takeoff_tolerance_m = 0.1;
  double heartbeat_timeout_s = 1.5;  // autopilot heartbeat unheard this long: LinkLost
  double telemetry_max_age_s = 0.5;
  double stream_before_mode_s = 1.0;
  double command_timeout_s = 1.0;  // a refused or unanswered command is resent after this
  double connect_timeout_s = 60;   // no heartbeat this long after start: Failed
  double ready_timeout_s = 120;    // from the first heartbeat until armed in the control mode
  double mode_timeout_s = 30;      // each phase's own limit
  double arm_timeout_s = 30;
  double takeoff_timeout_s = 30;
  // A landing's ways down, each tried when the one before was refused (MAV_RESULT_UNSUPPORTED or
  // DENIED: at once; an unsupported DO_SET_MODE is tried as SET_MODE instead) or did not show in
  // the heartbeat within its time-out: NAV_LAND, then the
  // autopilot's land mode, then a descent on the agent's own setpoints. Setpoints are streamed
  // until the autopilot shows its land mode or disarms, so no offboard-loss failsafe fires.
  double land_command_timeout_s = 5;
  double land_mode_timeout_s = 5;
  double land_descent_timeout_s = 40;  // from max_altitude_m (10) at 0.5 m/s takes 20 s
  double land_timeout_s = 60;          // the whole landing: still armed after this, Failed
  double status_every_s = 5;       // how often a wait says what it waits for
  OnLinkLost on_link_lost = OnLinkLost::Hover;
  OnStop on_stop = OnStop::Land;
  std::uint8_t own_sysid = 1, own_compid = 191;  // MAV_COMP_ID_ONBOARD_COMPUTER
};

class Session {
 public:
  Session(std::unique_ptr<mavlink::Link> link, SessionOptions options, std::shared_ptr<spdlog::logger> log,
          std::optional<mavlink::Signer> signer = std::nullopt, std::optional<mavlink::Verifier> verifier = std::nullopt);

  // Reads what the autopilot sent, waiting up to `wait` for the first bytes.
  void receive(std::chrono::milliseconds wait);
  // Reads what the autopilot sends until `until`, and at least once even when `until` has passed:
  // a control loop that runs late must still see the heartbeats that arrived meanwhile, or its own
  // stall would look like a silent autopilot.
  void receive_until(SteadyClock::time_point until);
  // One control step: advances the state machine and sends this step's messages. `command` is
  // the controller's output when it ran this step (only while Flying).
  Phase tick(const protocol::Command* command, SteadyClock::time_point now = SteadyClock::now());
  // The run is over (Ctrl-C, or the end): land (or hover, by on_stop) if airborne, else stop.
  void request_stop(SteadyClock::time_point now = SteadyClock::now());
  // Gives up (e.g. the controller failed): lands first if armed; then Failed with `reason`.
  void abort(const std::string& reason, SteadyClock::time_point now = SteadyClock::now()) { give_up(reason, now); }

  Phase phase() const { return phase_; }
  bool controller_may_run() const { return phase_ == Phase::Flying; }
  bool faulted() const { return phase_ == Phase::LinkLost || phase_ == Phase::PilotTookOver || phase_ == Phase::Failed; }
  // Nothing more to do: the session failed, or a stop has been carried out.
  bool finished() const;
  // Why the session failed (set with Failed, and while landing after giving up); empty otherwise.
  const std::string& failure() const { return failure_; }
  bool was_airborne() const { return was_airborne_; }
  hal::FlightState flight_state(SteadyClock::time_point now = SteadyClock::now()) const;
  // Altitude above ground as the controller sees it (NaN without fresh telemetry).
  double altitude(SteadyClock::time_point now) const;
  LandingStage landing_stage() const { return landing_stage_; }
  const Telemetry& telemetry() const { return telemetry_; }
  const mavlink::ParserStats& parser_stats() const { return parser_.stats(); }

 private:
  struct PendingCommand {
    mavlink::CommandLong command;
    int attempts = 0;
    SteadyClock::time_point sent_at{};
    bool refused_last = false;
    bool accepted = false;  // acknowledged: not resent (its effect shows in the telemetry)
    std::optional<std::uint8_t> last_result;  // the last COMMAND_ACK's result, if any came
  };

  template <typename M>
  void send(const M& message) {
    link_->send(encoder_.encode(message));
  }
  void enter(Phase next, SteadyClock::time_point now);
  void send_heartbeat(SteadyClock::time_point now);
  void send_setpoint(const Setpoint& sp, SteadyClock::time_point now);
  // A hover at hover_altitude_ (no motion at all without an altitude), and sending one.
  Setpoint hover_at(double altitude_now) const;
  void hover(SteadyClock::time_point now);
  void command(std::uint16_t id, std::array<float, 7> params, SteadyClock::time_point now);
  // Sends the command, or resends it when it was refused or unanswered for command_timeout_s.
  void keep_asking(std::uint16_t id, std::array<float, 7> params, SteadyClock::time_point now);
  void take_ack(const mavlink::CommandAck& ack, SteadyClock::time_point now);
  void take_status_text(const mavlink::StatusText& text);
  // Gives up with a one-line reason: lands first if the vehicle is armed.
  void give_up(const std::string& reason, SteadyClock::time_point now);
  void start_landing(SteadyClock::time_point now);
  // The Landing phase's step (session_landing.cpp): the stages of LandingStage, then disarmed.
  void tick_landing(SteadyClock::time_point now);
  void enter_landing_stage(LandingStage next, const std::string& why, SteadyClock::time_point now);
  // The pending command is `id` and the autopilot refused it for good (UNSUPPORTED or DENIED).
  bool refused_for_good(std::uint16_t id) const;
  bool refused_with(std::uint16_t id, std::uint8_t result) const;
  void send_land_set_mode(SteadyClock::time_point now);  // every command_timeout_s
  std::string answer_to(std::uint16_t id) const;  // "unanswered", or the last refusal
  void hold_while_landing(SteadyClock::time_point now);
  void descend(SteadyClock::time_point now);
  // A wait that lasted `limit_s`: gives up with `what`. Says every status_every_s what it waits for.
  bool out_of_time(SteadyClock::time_point since, double limit_s, const std::string& what, SteadyClock::time_point now);
  void report_wait(const std::string& what, SteadyClock::time_point now);
  std::string autopilot_said() const;  // " (autopilot's last warning: "...")", or nothing
  void drive_streams(SteadyClock::time_point now);
  // Ramps `sp` (when flying) and, for an autopilot that holds the altitude, turns it into a local
  // frame setpoint whose z moves towards `target_altitude` at the climb limit; then sends it.
  void send_motion(Setpoint sp, double target_altitude, bool ramp, SteadyClock::time_point now);
  const char* control_mode_name() const { return o_.profile.name == "px4" ? "OFFBOARD" : "GUIDED"; }

  std::unique_ptr<mavlink::Link> link_;
  SessionOptions o_;
  std::shared_ptr<spdlog::logger> log_;
  mavlink::Encoder encoder_;
  mavlink::Parser parser_;
  Telemetry telemetry_;
  StreamRequests streams_;
  AccelerationLimiter ramp_;
  Phase phase_ = Phase::WaitingForAutopilot;
  SteadyClock::time_point started_ = SteadyClock::now(), phase_since_{}, last_heartbeat_sent_{}, found_at_{};
  SteadyClock::time_point last_report_{}, last_setpoint_{}, on_ground_since_{}, landing_stage_since_{};
  LandingStage landing_stage_ = LandingStage::Command;
  bool land_by_set_mode_ = false;  // DO_SET_MODE unsupported: the land mode asked with SET_MODE
  SteadyClock::time_point land_set_mode_sent_{};
  std::optional<PendingCommand> pending_;
  std::string failure_;
  std::string last_status_text_;  // the last warning, or the last text while there was none
  bool last_text_was_warning_ = false;
  bool stop_requested_ = false;
  bool was_airborne_ = false;  // armed at some point of this session
  std::optional<double> ground_z_;  // local z on the ground, for an autopilot that holds altitude
  std::optional<double> ground_z_average_;  // its running average before arming
  double z_setpoint_ = 0;           // the local z sent to such an autopilot, ramped
  double hover_altitude_ = 0;   // altitude held after a fault
  double last_altitude_ = NAN;  // the last fresh altitude, however old now
  std::uint64_t invalid_commands_ = 0;
};

}  // namespace swarmsweep::autopilot
