#include "swarmsweep/sim/sim_agent.hpp"

#include <spdlog/sinks/null_sink.h>

namespace swarmsweep::sim {

DeviceSet check_devices(const std::string& approach, const controllers::ControllerParams& params,
                        const SimCapabilities& capabilities) {
  SimRobot robot(0, 0, std::make_shared<spdlog::logger>("check", std::make_shared<spdlog::sinks::null_sink_mt>()),
                 capabilities.devices, capabilities.backend);
  protocol::SensorBundle bundle;
  bundle.period_s = 0.1;
  bundle.sender_positions = capabilities.sender_positions;
  bundle.pheromone.available = capabilities.pheromones;
  robot.load(bundle);
  controllers::make_controller(approach, params)->init(robot);
  return robot.asked();
}

SimAgent::SimAgent(int id, const std::string& approach, const controllers::ControllerParams& params,
                   std::uint64_t run_seed, std::shared_ptr<spdlog::logger> logger, DeviceSet devices,
                   std::string backend)
    : robot_(id, run_seed, std::move(logger), devices, std::move(backend)), controller_(controllers::make_controller(approach, params)) {}

protocol::Command SimAgent::step(const protocol::SensorBundle& bundle) {
  protocol::Command command;
  step(bundle, command);
  return command;
}

void SimAgent::step(const protocol::SensorBundle& bundle, protocol::Command& command) {
  robot_.load(bundle);
  run_controller(command);
}

void SimAgent::step_consuming(protocol::SensorBundle& bundle, protocol::Command& command) {
  robot_.consume(bundle);
  run_controller(command);
}

void SimAgent::run_controller(protocol::Command& command) {
  if (!initialised_) {
    // Devices exist only once the first bundle says which the scenario grants (e.g. pheromones).
    controller_->init(robot_);
    robot_.seal();
    initialised_ = true;
  }
  controller_->step();
  robot_.command(command);
  telemetry_ = controller_->telemetry();
  command.parent = telemetry_.parent;
}

}  // namespace swarmsweep::sim
