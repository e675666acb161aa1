// One simulated agent: a controller on a SimRobot, fed one bundle per step. The in-process runner
// and the agent process both run exactly this.
#pragma once

#include "swarmsweep/controllers/controller_factory.hpp"
#include "swarmsweep/sim/sim_robot.hpp"

#include <memory>
#include <string>

namespace swarmsweep::sim {

// What the simulator grants this scenario's controllers, beyond the devices every UAV has.
struct SimCapabilities {
  bool sender_positions = false;
  bool pheromones = false;
  DeviceSet devices;           // a real vehicle may lack some
  std::string backend = "sim";  // named in the missing-device message
};

// Initialises a throwaway controller against a sim robot with these capabilities, so that a
// missing device is reported at start-up (throws hal::MissingDevice) rather than at the first step.
// Returns the devices the controller asked for.
DeviceSet check_devices(const std::string& approach, const controllers::ControllerParams& params,
                        const SimCapabilities& capabilities);

class SimAgent {
 public:
  // Throws std::invalid_argument for an unknown approach, hal::MissingDevice for a missing device.
  SimAgent(int id, const std::string& approach, const controllers::ControllerParams& params,
           std::uint64_t run_seed, std::shared_ptr<spdlog::logger> logger, DeviceSet devices = {},
           std::string backend = "sim");

  SimAgent(const SimAgent&) = delete;
  SimAgent& operator=(const SimAgent&) = delete;

  protocol::Command step(const protocol::SensorBundle& bundle);
  // The same into `command`, keeping its storage (the in-process runner steps thousands of agents).
  void step(const protocol::SensorBundle& bundle, protocol::Command& command);
  // The same, taking the inbox's payloads from `bundle` (SimRobot::consume) rather than copying them.
  void step_consuming(protocol::SensorBundle& bundle, protocol::Command& command);
  // What the controller reported at the last step (not part of the command's setpoint).
  const controllers::Telemetry& telemetry() const { return telemetry_; }
  int id() const { return robot_.id(); }

 private:
  void run_controller(protocol::Command& command);
  SimRobot robot_;
  std::unique_ptr<controllers::Controller> controller_;
  bool initialised_ = false;
  controllers::Telemetry telemetry_;
};

}  // namespace swarmsweep::sim
