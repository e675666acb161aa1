// Hardware in the loop, the world's side: for each real vehicle of the scenario's hil section, it
// reads the telemetry its agent publishes, puts the vehicle where the telemetry says (HilFrame),
// passes its radio frames into the radio medium, and publishes the world's virtual sensing of it
// on the perception topics that the real backend reads. It never sends a vehicle a command.
// Not thread-safe: the lockstep server calls it under its own mutex (its readers have no listener).
#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/world/coverage_run.hpp"

#include <spdlog/logger.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <vector>

namespace swarmsweep::server {

class HilBridge {
 public:
  HilBridge(dds::Participant& participant, const config::Scenario& scenario, std::shared_ptr<spdlog::logger> log);
  ~HilBridge();

  bool real(int id) const;
  // Its agent reports the controller in command, with the pose it armed at.
  bool joined(int id);
  // Before the world steps: each real vehicle moves to its latest telemetry, with its sampling
  // flag, parent and broadcasts as its command; one silent for hil.telemetry_timeout_s, or made
  // to hover by its agent, leaves the run (the reason is recorded).
  void before_advance(world::CoverageRun& run, std::vector<protocol::Command>& commands,
                      std::vector<const protocol::Command*>& pointers);
  // After the world stepped: the virtual perception of each real vehicle goes to its agent.
  void after_advance(const world::World& world);
  // Per UAV: a real vehicle's telemetry age now, s (NaN for simulated UAVs and before any).
  const std::vector<double>& link_ages();
  // For metrics.json: each vehicle's start pose, telemetry and link statistics, and why it left.
  nlohmann::json report() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmsweep::server
