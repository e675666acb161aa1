// The real backend's control loop: free-running on the wall clock at the control rate. Each step
// it reads the autopilot and the perception topics into one sensor bundle, runs the controller on
// it (the same SimAgent code as in the simulator) while the session is flying, and sends the
// command on as a setpoint and radio broadcasts.
#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/sim/sim_robot.hpp"

#include <spdlog/logger.h>

#include <atomic>
#include <memory>
#include <string>

namespace swarmsweep::vehicle {

struct VehicleRunOptions {
  int agent_id = 0;
  config::Scenario scenario;
  std::string step_log;  // JSON lines of bundles and commands; empty = none
};

// The devices a real vehicle offers its controller: those the scenario's vehicle.devices takes from DDS.
sim::DeviceSet offered_devices(const config::VehicleDevices& devices);

// Returns the process exit code: 0 stopped after a normal flight, 1 on a failed session or a
// controller error, 130 when stopped while flying or after a fault (the fault is in the log).
int run_vehicle(const VehicleRunOptions& options, const std::atomic<bool>& stop, std::shared_ptr<spdlog::logger> log);

}  // namespace swarmsweep::vehicle
