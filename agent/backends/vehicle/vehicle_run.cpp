#include "vehicle_run.hpp"

#include "perception_link.hpp"
#include "vehicle_status.hpp"
#include "step_log.hpp"
#include "swarmsweep/autopilot/session.hpp"
#include "swarmsweep/sim/sim_agent.hpp"

#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

namespace swarmsweep::vehicle {

namespace {

autopilot::SessionOptions session_options(const config::VehicleParams& v) {
  autopilot::SessionOptions o;
  o.profile = autopilot::profile_named(v.autopilot);
  o.limits = {v.max_speed_m_s, v.max_climb_m_s, v.max_yaw_rate_deg_s, v.altitude_gain, v.min_altitude_m, v.max_altitude_m};
  o.takeoff_altitude_m = v.takeoff_altitude_m;
  o.heartbeat_timeout_s = v.heartbeat_timeout_s;
  o.telemetry_max_age_s = v.telemetry_max_age_s;
  o.stream_before_mode_s = v.stream_before_mode_s;
  o.command_timeout_s = v.command_timeout_s;
  o.command_attempts = v.command_attempts;
  o.on_link_lost = v.on_link_lost == "land" ? autopilot::OnLinkLost::Land : autopilot::OnLinkLost::Hover;
  return o;
}

std::optional<mavlink::SecretKey> signing_key(const config::VehicleParams& v) {
  if (v.signing_key_file.empty()) return std::nullopt;
  std::ifstream in(v.signing_key_file);
  if (!in) throw std::runtime_error("cannot read the MAVLink signing key file " + v.signing_key_file);
  std::string text;
  std::getline(in, text);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  if (text.empty()) throw std::runtime_error("the MAVLink signing key file " + v.signing_key_file + " is empty");
  return mavlink::key_from_text(text);
}

}  // namespace

sim::DeviceSet offered_devices(const config::VehicleDevices& d) {
  return {d.boundary_camera == "dds", d.obstacle_sensor == "dds", d.relative_positioning == "dds", d.radio == "dds"};
}

int run_vehicle(const VehicleRunOptions& options, const std::atomic<bool>& stop, std::shared_ptr<spdlog::logger> log) {
  const auto& s = options.scenario;
  const auto& v = s.vehicle;
  const auto key = signing_key(v);
  std::optional<mavlink::Signer> signer;
  std::optional<mavlink::Verifier> verifier;
  if (key) {
    signer.emplace(*key, 0);
    verifier.emplace(*key, v.accept_unsigned);
  }
  const auto options_of_session = session_options(v);
  autopilot::Session session(mavlink::open_link(mavlink::parse_link_url(v.mavlink)), options_of_session, log,
                             std::move(signer), std::move(verifier));
  dds::Participant participant(s.lockstep.domain, "swarmsweep-vehicle-" + std::to_string(options.agent_id));
  PerceptionLink perception(participant, options.agent_id, s.agents, v.devices, v.perception_max_age_s);
  VehicleStatusPublisher status(participant, options.agent_id, options_of_session);
  sim::SimAgent agent(options.agent_id, s.approach, s.controllers, s.seed, log, offered_devices(v.devices), "mavlink");
  std::optional<StepLog> step_log;
  if (!options.step_log.empty()) step_log.emplace(options.step_log, options.agent_id, s.approach, s.seed);
  log->info("agent {} ({}, backend mavlink, {} autopilot) on {}: waiting for the autopilot", options.agent_id,
            s.approach, v.autopilot, v.mavlink);

  const auto period = std::chrono::duration_cast<autopilot::SteadyClock::duration>(std::chrono::duration<double>(s.period_s()));
  auto next = autopilot::SteadyClock::now();
  std::int64_t step = 0;
  bool controller_failed = false;
  while (!stop) {
    next += period;
    for (auto now = autopilot::SteadyClock::now(); now < next; now = autopilot::SteadyClock::now()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next - now);
      session.receive(std::clamp(left, std::chrono::milliseconds(0), std::chrono::milliseconds(20)));
    }
    const auto now = autopilot::SteadyClock::now();
    if (now - next > 5 * period) {
      log->warn("control loop {:.0f} ms late: skipping ahead", std::chrono::duration<double, std::milli>(now - next).count());
      next = now;
    }
    std::optional<protocol::Command> command;
    if (session.controller_may_run() && !controller_failed) {
      protocol::SensorBundle bundle;
      bundle.agent_id = options.agent_id;
      bundle.step = step;
      bundle.time_s = static_cast<double>(step) * s.period_s();
      bundle.period_s = s.period_s();
      const auto fs = session.flight_state(now);
      bundle.altitude = fs.altitude;
      bundle.body_velocity = {fs.body_velocity.x(), fs.body_velocity.y(), fs.body_velocity.z()};
      bundle.yaw = fs.yaw;
      bundle.yaw_rate = fs.yaw_rate;
      perception.fill(bundle, wall_clock_s());
      try {
        command = agent.step(bundle);
      } catch (const std::exception& e) {
        log->error("controller failed at step {}: {}; hovering", step, e.what());
        controller_failed = true;
      }
      if (command) {
        perception.broadcast(command->outbox, wall_clock_s());
        if (step_log) step_log->write(bundle, *command, "flying");
        ++step;
      }
    }
    const auto phase = session.tick(command ? &*command : nullptr, now);
    status.update(session, command ? &*command : nullptr, step, now);
    if (phase == autopilot::Phase::Failed) {
      log->error("autopilot session failed: the agent stops");
      return 1;
    }
  }
  log->info("stopped after {} controller steps ({}); MAVLink frames {} (bad CRC {}, bad signature {})", step,
            autopilot::to_string(session.phase()), session.parser_stats().frames, session.parser_stats().bad_crc,
            session.parser_stats().bad_signature);
  if (controller_failed) return 1;
  return session.faulted() || session.phase() == autopilot::Phase::Flying ? 130 : 0;
}

}  // namespace swarmsweep::vehicle
