#include "inprocess_runner.hpp"

#include "swarmsweep/record/world_frames.hpp"
#include "swarmsweep/sim/sim_agent.hpp"

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <optional>

namespace swarmsweep::inproc {

world::RunRecord run_inprocess(const config::Scenario& scenario,
                               const std::function<void(const Progress&)>& on_progress, int progress_every,
                               std::shared_ptr<spdlog::logger> agent_logger, bool record) {
  if (!agent_logger) agent_logger = std::make_shared<spdlog::logger>("agents", std::make_shared<spdlog::sinks::null_sink_mt>());
  const auto params = config::resolved_world(scenario);
  sim::SimCapabilities capabilities;
  capabilities.sender_positions = params.radio_sender_position.value_or(false);
  capabilities.pheromones = params.pheromone_enabled.value_or(false);
  const auto asked = sim::check_devices(scenario.approach, scenario.controllers, capabilities);
  world::CoverageRun run(scenario);
  run.world().set_relative_positioning(asked.relative_positioning);
  std::optional<record::Recorder> recorder;
  if (record) {
    recorder.emplace(run.world(), scenario.approach, scenario.seed);
    recorder->add(run.world());
    run.on_step = [&](const world::World& w) { recorder->add(w); };
  }
  // Controllers keep references to their robots, so agents stay where they are built.
  std::vector<std::unique_ptr<sim::SimAgent>> agents;
  for (int id = 0; id < scenario.agents; ++id) {
    agents.push_back(std::make_unique<sim::SimAgent>(id, scenario.approach, scenario.controllers, scenario.seed,
                                                     agent_logger));
  }
  std::vector<protocol::Command> commands(agents.size());
  std::vector<const protocol::Command*> pointers(agents.size(), nullptr);
  while (!run.finished()) {
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (!run.world().uavs()[i].alive) {
        pointers[i] = nullptr;
        continue;
      }
      agents[i]->step_consuming(run.world().bundle_to_consume(i), commands[i]);
      pointers[i] = &commands[i];
    }
    run.advance(pointers);
    if (on_progress && progress_every > 0 && run.world().step() % progress_every == 0) {
      on_progress({run.world().step(), run.world().time_s(), run.world().coverage().covered_fraction()});
    }
  }
  auto result = run.record();
  if (recorder) result.recording = recorder->finish();
  return result;
}

}  // namespace swarmsweep::inproc
