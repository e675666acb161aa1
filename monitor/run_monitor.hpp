// Subscribes to a run's progress and result topics. The result is durable (transient local), so
// a monitor started late, or after the run is over while the world still lingers, gets it all.
#pragma once

#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/report/result_wire.hpp"

#include <spdlog/logger.h>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>

namespace swarmsweep::monitor {

struct ProgressView {
  std::int64_t step = 0;
  double time_s = 0;
  double covered_fraction = 0;
  double steps_per_s = 0;
  int live_agents = 0;
  int total_agents = 0;
};

class RunMonitor {
 public:
  RunMonitor(int domain, std::shared_ptr<spdlog::logger> log);
  ~RunMonitor();
  // Waits for the result, calling on_progress for progress updates (at most every `every_s`).
  // Returns nothing on timeout, stop, or when the world is gone (world_lost()).
  std::optional<report::ReceivedResult> wait(const std::function<void(const ProgressView&)>& on_progress,
                                             double every_s, double timeout_s, const std::atomic<bool>& stop);
  void acknowledge(std::int64_t steps);
  // The world was there, then its participant was dropped before a result: its process is gone.
  bool world_lost() const;
  std::int64_t last_step() const;
  dds::Participant& participant();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmsweep::monitor
