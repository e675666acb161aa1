// The world simulator's side of the lockstep over DDS (SPEC section 4): publish step k to every
// live agent, wait until each has answered step k (re-sending to the silent ones), declare an
// agent failed on lost liveliness or a missed wall-clock deadline, integrate, repeat.
#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/world/coverage_run.hpp"

#include <spdlog/logger.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace swarmsweep::server {

struct LockstepProgress {
  std::int64_t step;
  double time_s;
  double covered_fraction;
  double steps_per_s;
  std::size_t live_agents;
};

struct LockstepTiming {
  double wall_s = 0;         // from the first step to the last
  double steps_per_s = 0;
  double join_wall_s = 0;    // waiting for the agents
  std::size_t joined = 0;    // agents that joined before the lockstep started
  std::size_t over_local_link = 0;  // of them, stepped over the local link (lockstep.transport local)
  std::int64_t resends = 0;  // steps re-sent to an agent that had not answered
  std::string error;         // why the lockstep ended early, if a DDS callback failed
  bool interrupted = false;  // stopped (Ctrl-C) before the run's end
};

class LockstepServer {
 public:
  LockstepServer(const config::Scenario& scenario, std::shared_ptr<spdlog::logger> log);
  ~LockstepServer();

  // Runs the whole lockstep; `stop` (e.g. set by SIGINT) ends it early.
  world::RunRecord run(const std::function<void(const LockstepProgress&)>& on_progress,
                       const std::atomic<bool>& stop);
  // Publishes the result durably and keeps it available until a monitor acknowledges it or
  // `linger_s` passes. Returns whether a monitor acknowledged.
  bool publish_result(const world::RunRecord& record, const nlohmann::json& metrics,
                      const std::atomic<bool>& stop);
  const LockstepTiming& timing() const { return timing_; }
  // Hardware in the loop: the real vehicles' start poses, link statistics and why any left; null
  // without real vehicles.
  nlohmann::json hil_report() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  LockstepTiming timing_;
};

}  // namespace swarmsweep::server
