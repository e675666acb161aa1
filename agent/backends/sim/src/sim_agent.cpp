#include "swarmsweep/sim/sim_agent.hpp"

namespace swarmsweep::sim {

SimAgent::SimAgent(int id, const std::string& approach, const controllers::ControllerParams& params,
                   std::uint64_t run_seed, std::shared_ptr<spdlog::logger> logger)
    : robot_(id, run_seed, std::move(logger)), controller_(controllers::make_controller(approach, params)) {}

protocol::Command SimAgent::step(const protocol::SensorBundle& bundle) {
  robot_.load(bundle);
  if (!initialised_) {
    // Devices exist only once the first bundle says which the scenario grants (e.g. pheromones).
    controller_->init(robot_);
    initialised_ = true;
  }
  controller_->step();
  return robot_.command();
}

}  // namespace swarmsweep::sim
