// agent: one UAV's process. One controller on one HAL backend, chosen at run time.
#include "backends/dds/dds_sim_link.hpp"

#include "swarmsweep/config/app.hpp"
#include "swarmsweep/config/same_libm.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/mavlink/link.hpp"
#include "swarmsweep/sim/sim_agent.hpp"
#include "step_log.hpp"
#include "vehicle_run.hpp"

#include <iostream>
#include <optional>

using namespace swarmsweep;

int main(int argc, char** argv) {
  swarmsweep::config::use_the_libm_every_cpu_has(argv);
  return config::run_main("agent", [&] {
    CLI::App app{"One UAV agent: runs a swarm controller against a hardware abstraction layer backend."};
    config::ScenarioOptions options;
    options.add_to(app, true);
    int id = -1;
    std::string backend = "sim";
    double wait_world_s = 120;
    app.add_option("--id", id, "this agent's id, 0..agents-1")->required()->transform(config::whole_number_in(0, 999));
    std::string mavlink_url, autopilot_name, step_log;
    app.add_option("--backend", backend, "sim (lockstep world simulator over DDS) | mavlink (a PX4 or ArduPilot vehicle)")
        ->check(CLI::IsMember({"sim", "mavlink"}));
    app.add_option("--mavlink", mavlink_url, "mavlink backend: udp://[HOST]:PORT, udpout://HOST:PORT, tcp://HOST:PORT or serial:///dev/X[:BAUD] "
                                             "(default: the scenario's vehicle.mavlink)");
    app.add_option("--autopilot", autopilot_name, "mavlink backend: px4 | ardupilot (default: the scenario's vehicle.autopilot)")
        ->check(CLI::IsMember({"px4", "ardupilot"}));
    app.add_option("--step-log", step_log, "write every step's sensor bundle and command here (JSON lines; agent_replay reads it)");
    app.add_option("--wait-world-s", wait_world_s, "give up when no world simulator appears for this long")
        ->check(config::positive_number());
    config::ProcessOptions process;
    process.add_to(app, true);
    if (const auto code = config::parse_command_line(app, argc, argv, "agent")) return *code;
    auto log = config::setup_logging("agent-" + std::to_string(id), process.log_file, process.log_level);
    const auto scenario = options.load();
    if (id >= scenario.agents) {
      throw config::ConfigError("--id: " + std::to_string(id) + " is not below the number of agents (" +
                                std::to_string(scenario.agents) + ")");
    }
    try {
      controllers::require_available(scenario.approach);
    } catch (const std::invalid_argument& e) {
      throw config::ConfigError(e.what());
    }
    const auto world = config::resolved_world(scenario);
    if (backend == "mavlink") {
      auto vehicle_scenario = scenario;
      if (!mavlink_url.empty()) vehicle_scenario.vehicle.mavlink = mavlink_url;
      if (!autopilot_name.empty()) vehicle_scenario.vehicle.autopilot = autopilot_name;
      try {
        mavlink::parse_link_url(vehicle_scenario.vehicle.mavlink);
      } catch (const mavlink::LinkError& e) {
        throw config::ConfigError(std::string("--mavlink: ") + e.what());
      }
      sim::SimCapabilities real;  // a real radio reports no sender positions; there are no pheromones
      real.devices = vehicle::offered_devices(vehicle_scenario.vehicle.devices);
      real.backend = "mavlink";
      if (scenario.hil.real(id)) {  // in the loop, the world senses for it as for a simulated UAV
        real.sender_positions = world.radio_sender_position.value_or(false);
        real.pheromones = world.pheromone_enabled.value_or(false);
        real.backend = "mavlink in the loop";
      }
      try {
        sim::check_devices(scenario.approach, scenario.controllers, real);
      } catch (const hal::MissingDevice& e) {
        throw config::ConfigError(std::string(e.what()) + " (see the scenario's vehicle.devices)");
      }
      swarmsweep::dds::load_profiles(process.dds_profile);
      const auto& stop = config::install_stop_handler();
      return vehicle::run_vehicle({id, vehicle_scenario, step_log}, stop, log);
    }
    try {
      sim::SimCapabilities simulated;
      simulated.sender_positions = world.radio_sender_position.value_or(false);
      simulated.pheromones = world.pheromone_enabled.value_or(false);
      sim::check_devices(scenario.approach, scenario.controllers, simulated);
    } catch (const hal::MissingDevice& e) {
      throw config::ConfigError(std::string(e.what()) + " (see the scenario's world section)");
    }
    swarmsweep::dds::load_profiles(process.dds_profile);
    const auto& g_stop = config::install_stop_handler();

    sim::SimAgent controller(id, scenario.approach, scenario.controllers, scenario.seed, log);
    agent::SimLinkOptions link_options{id, scenario.lockstep.domain, scenario.approach,
                                       wait_world_s, std::max(30.0, 4 * scenario.lockstep.deadline_s),
                                       scenario.lockstep.liveliness_lease_s, scenario.lockstep.rejoin_after_s,
                                       scenario.lockstep.transport == "local", scenario.free_running()};
    std::optional<vehicle::StepLog> sim_step_log;
    if (!step_log.empty()) sim_step_log.emplace(step_log, id, scenario.approach, scenario.seed);
    agent::DdsSimLink link(link_options, [&](const protocol::SensorBundle& b) {
      auto command = controller.step(b);
      if (sim_step_log) sim_step_log->write(b, command, "sim", controller.telemetry().formation_error_m);
      return command;
    }, log);
    log->info("agent {} ({}, backend {}) on domain {}: waiting for the world", id, scenario.approach, backend,
              scenario.lockstep.domain);
    switch (link.run(g_stop)) {
      case agent::LinkOutcome::Finished:
        log->info("run finished after {} steps", link.steps_done());
        return 0;
      case agent::LinkOutcome::Interrupted:
        log->warn("interrupted after {} steps", link.steps_done());
        return 130;
      case agent::LinkOutcome::NoWorld:
        switch (link.world_heard()) {
          case agent::WorldHeard::Nothing:
            log->error("no world simulator on domain {} after {} s", scenario.lockstep.domain, wait_world_s);
            break;
          case agent::WorldHeard::OtherRunOnly:
            log->error("no world simulator of this agent's run on domain {} after {} s: a run already going there "
                       "steps another agent {} (give each run a domain of its own: --domain)",
                       scenario.lockstep.domain, wait_world_s, id);
            break;
          case agent::WorldHeard::MatchedOnly:
            log->error("a world simulator on domain {} matched agent {} but sent it no step in {} s (did its run "
                       "start without this agent? see the world's log)", scenario.lockstep.domain, id, wait_world_s);
            break;
        }
        return 1;
      case agent::LinkOutcome::WorldSilent:
        log->error("the world simulator went silent after {} steps", link.steps_done());
        return 1;
      case agent::LinkOutcome::WorldLost:
        log->error("lost the world simulator (its DDS participant or its local link is gone) after {} steps", link.steps_done());
        return 1;
      case agent::LinkOutcome::ControllerError:
        log->error("{}", link.error_message());
        return 1;
    }
    return 1;
  });
}
