// One simulated agent: a controller on a SimRobot, fed one bundle per step. The in-process runner
// and the agent process both run exactly this.
#pragma once

#include "swarmsweep/controllers/controller_factory.hpp"
#include "swarmsweep/sim/sim_robot.hpp"

#include <memory>
#include <string>

namespace swarmsweep::sim {

class SimAgent {
 public:
  // Throws std::invalid_argument for an unknown approach, hal::MissingDevice for a missing device.
  SimAgent(int id, const std::string& approach, const controllers::ControllerParams& params,
           std::uint64_t run_seed, std::shared_ptr<spdlog::logger> logger);

  SimAgent(const SimAgent&) = delete;
  SimAgent& operator=(const SimAgent&) = delete;

  protocol::Command step(const protocol::SensorBundle& bundle);
  int id() const { return robot_.id(); }

 private:
  SimRobot robot_;
  std::unique_ptr<controllers::Controller> controller_;
  bool initialised_ = false;
};

}  // namespace swarmsweep::sim
