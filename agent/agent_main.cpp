// agent: one UAV's process. One controller on one HAL backend, chosen at run time.
#include "backends/dds/dds_sim_link.hpp"

#include "swarmsweep/config/app.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/sim/sim_agent.hpp"

#include <iostream>

using namespace swarmsweep;

int main(int argc, char** argv) {
  return config::run_main("agent", [&] {
    CLI::App app{"One UAV agent: runs a swarm controller against a hardware abstraction layer backend."};
    config::ScenarioOptions options;
    options.add_to(app, true);
    int id = -1;
    std::string backend = "sim";
    double wait_world_s = 120;
    app.add_option("--id", id, "this agent's id, 0..agents-1")->required()->check(CLI::Range(0, 999));
    app.add_option("--backend", backend, "sim (lockstep world simulator over DDS)")->check(CLI::IsMember({"sim"}));
    app.add_option("--wait-world-s", wait_world_s, "give up when no world simulator appears for this long")
        ->check(CLI::PositiveNumber);
    config::ProcessOptions process;
    process.add_to(app, true);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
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
    try {
      sim::check_devices(scenario.approach, scenario.controllers,
                         {world.radio_sender_position.value_or(false), world.pheromone_enabled.value_or(false)});
    } catch (const hal::MissingDevice& e) {
      throw config::ConfigError(std::string(e.what()) + " (see the scenario's world section)");
    }
    swarmsweep::dds::load_profiles(process.dds_profile);
    const auto& g_stop = config::install_stop_handler();

    sim::SimAgent controller(id, scenario.approach, scenario.controllers, scenario.seed, log);
    agent::SimLinkOptions link_options{id, scenario.lockstep.domain, scenario.approach,
                                       wait_world_s, std::max(30.0, 4 * scenario.lockstep.deadline_s),
                                       scenario.lockstep.liveliness_lease_s};
    agent::DdsSimLink link(link_options, [&](const protocol::SensorBundle& b) { return controller.step(b); }, log);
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
        log->error("no world simulator on domain {} after {} s", scenario.lockstep.domain, wait_world_s);
        return 1;
      case agent::LinkOutcome::WorldSilent:
        log->error("the world simulator went silent after {} steps", link.steps_done());
        return 1;
      case agent::LinkOutcome::ControllerError:
        return 1;
    }
    return 1;
  });
}
