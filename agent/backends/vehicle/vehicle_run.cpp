#include "vehicle_run.hpp"

#include "hil_link.hpp"
#include "perception_link.hpp"
#include "vehicle_status.hpp"
#include "step_log.hpp"
#include "swarmsweep/autopilot/session.hpp"
#include "swarmsweep/sim/sim_agent.hpp"

#include <spdlog/fmt/fmt.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

namespace swarmsweep::vehicle {

namespace {

autopilot::SessionOptions session_options(const config::VehicleParams& v) {
  autopilot::SessionOptions o;
  o.profile = autopilot::profile_named(v.autopilot);
  o.limits = {v.max_speed_m_s, v.max_climb_m_s,  v.max_yaw_rate_deg_s, v.altitude_gain,
              v.min_altitude_m, v.max_altitude_m, v.max_accel_m_s2};
  const auto& r = v.streams;
  o.streams = {{mavlink::Attitude::kId, "ATTITUDE", r.attitude_hz},
               {mavlink::LocalPositionNed::kId, "LOCAL_POSITION_NED", r.local_position_hz},
               {mavlink::DistanceSensor::kId, "DISTANCE_SENSOR", r.distance_sensor_hz},
               {mavlink::Altitude::kId, "ALTITUDE", r.altitude_hz},
               {mavlink::SysStatus::kId, "SYS_STATUS", r.sys_status_hz},
               {mavlink::ExtendedSysState::kId, "EXTENDED_SYS_STATE", r.extended_sys_state_hz},
               {mavlink::EkfStatusReport::kId, "EKF_STATUS_REPORT", r.ekf_status_hz}};
  o.takeoff_altitude_m = v.takeoff_altitude_m;
  o.heartbeat_timeout_s = v.heartbeat_timeout_s;
  o.telemetry_max_age_s = v.telemetry_max_age_s;
  o.stream_before_mode_s = v.stream_before_mode_s;
  o.command_timeout_s = v.command_timeout_s;
  o.connect_timeout_s = v.connect_timeout_s;
  o.ready_timeout_s = v.ready_timeout_s;
  o.mode_timeout_s = v.mode_timeout_s;
  o.arm_timeout_s = v.arm_timeout_s;
  o.takeoff_timeout_s = v.takeoff_timeout_s;
  o.land_command_timeout_s = v.land_command_timeout_s;
  o.land_mode_timeout_s = v.land_mode_timeout_s;
  o.land_descent_timeout_s = v.land_descent_timeout_s;
  o.land_timeout_s = v.land_timeout_s;
  o.on_link_lost = v.on_link_lost == "land" ? autopilot::OnLinkLost::Land : autopilot::OnLinkLost::Hover;
  o.on_stop = v.on_stop == "hover" ? autopilot::OnStop::Hover : autopilot::OnStop::Land;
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
  dds::Participant participant(s.lockstep.domain, "swarmsweep-vehicle-" + std::to_string(options.agent_id), 0,
                               dds::agent_participant_id(options.agent_id));
  const bool in_the_loop = s.hil.real(options.agent_id);
  PerceptionLink perception(participant, options.agent_id, s.agents, v.devices, v.perception_max_age_s, !in_the_loop);
  std::optional<HilLink> hil;
  if (in_the_loop) hil.emplace(participant, s, options.agent_id, log);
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
  bool stopping = false;
  while (!session.finished()) {
    if (stop && !stopping) {
      stopping = true;
      log->info("stop requested while {}", autopilot::to_string(session.phase()));
      session.request_stop();
    }
    next += period;
    session.receive_until(next);
    const auto now = autopilot::SteadyClock::now();
    if (now - next > 5 * period) {
      log->warn("control loop {:.0f} ms late: skipping ahead", std::chrono::duration<double, std::milli>(now - next).count());
      next = now;
    }
    if (hil) {
      hil->update(session, now);
      if (hil->run_over() && !stopping) {
        stopping = true;
        log->info("the run is over: {}", v.on_stop == "land" ? "landing" : "stopping");
        session.request_stop(now);
      }
    }
    std::optional<protocol::Command> command;
    if (session.controller_may_run() && !controller_failed && (!hil || hil->controller_may_run())) {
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
      if (hil) hil->fill(bundle);
      try {
        command = agent.step(bundle);
      } catch (const std::exception& e) {
        controller_failed = true;
        session.abort(fmt::format("controller failed at step {}: {}", step, e.what()), now);
      }
      if (command) {
        perception.broadcast(command->outbox, wall_clock_s());
        if (step_log) step_log->write(bundle, *command, "flying", agent.telemetry().formation_error_m);
        ++step;
      }
    }
    session.tick(command ? &*command : nullptr, now);
    status.update(session, command ? &*command : nullptr, step, now);
    if (hil) hil->publish(session, command ? &*command : nullptr, step, now);
  }
  const auto& ps = session.parser_stats();
  log->info("stopped after {} controller steps ({}); MAVLink frames {} (bad CRC {}, bad signature {}, unknown ids {})",
            step, autopilot::to_string(session.phase()), ps.frames, ps.bad_crc, ps.bad_signature, ps.unknown_message);
  if (!session.failure().empty()) {
    log->error("the agent stops: {}", session.failure());
    return 1;
  }
  if (controller_failed) return 1;
  if (hil && hil->world_lost()) return 1;
  if (hil && hil->run_over() && !stop) return session.faulted() ? 130 : 0;
  return session.faulted() || session.was_airborne() ? 130 : 0;
}

}  // namespace swarmsweep::vehicle
