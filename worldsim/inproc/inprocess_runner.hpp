// Steps the world and every agent's controller in one process, handing bundles and commands over
// in memory: the same code and bytes as a multi-process DDS run, without the transport.
#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/world/coverage_run.hpp"

#include <functional>
#include <memory>

namespace swarmsweep::inproc {

struct Progress {
  std::int64_t step;
  double time_s;
  double covered_fraction;
};

// Runs to completion or the time limit. `on_progress` is called every `progress_every` steps.
// Without `record`, the result has no recording (and the run spends nothing on one).
world::RunRecord run_inprocess(const config::Scenario& scenario,
                               const std::function<void(const Progress&)>& on_progress = {},
                               int progress_every = 0,
                               std::shared_ptr<spdlog::logger> agent_logger = nullptr, bool record = true);

}  // namespace swarmsweep::inproc
