// The agent's end of the lockstep: receives its SensorStep over DDS (or the world's local link),
// runs one control step, answers with its CommandStep. A re-sent step gets the cached answer (the controller runs once
// per step, so its random stream never depends on the transport).
#pragma once

#include "swarmsweep/protocol/step_data.hpp"

#include <spdlog/logger.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace swarmsweep::agent {

struct SimLinkOptions {
  int id = 0;
  int domain = 0;
  std::string approach;
  double wait_world_s = 120;   // give up when no world appears for this long
  double world_silent_s = 30;  // give up when the world stops sending mid-run
  double liveliness_lease_s = 4;
  // No world matched both ways (reads this agent's status, writes its steps) this long after
  // joining: discovery or a DDS-Security handshake stalled, or there is no world yet. The agent
  // recreates its participant and joins again.
  double rejoin_after_s = 20;
  // lockstep.transport local: step over the world's local link when the world is on this
  // machine (and network namespace), else over DDS.
  bool local_link = false;
  // lockstep.free_running: the world never re-sends a step, so a lost step 0 must not keep the
  // agent out of its run: it takes the first world it hears, whatever the step.
  bool free_running = false;
};

// WorldLost: the world's participant was dropped (its process is gone); WorldSilent: it is
// there but sends nothing; ControllerError: the controller or the link failed (error_message()).
enum class LinkOutcome { Finished, NoWorld, WorldSilent, WorldLost, Interrupted, ControllerError };
// What an agent that found no world of its own did hear: nothing, a world that matched it but
// never stepped it, or only the steps of a run already going on the domain.
enum class WorldHeard { Nothing, MatchedOnly, OtherRunOnly };

class DdsSimLink {
 public:
  using StepFunction = std::function<protocol::Command(const protocol::SensorBundle&)>;
  DdsSimLink(const SimLinkOptions& options, StepFunction step, std::shared_ptr<spdlog::logger> log);
  ~DdsSimLink();
  LinkOutcome run(const std::atomic<bool>& stop);
  std::int64_t steps_done() const;
  std::string error_message() const;
  WorldHeard world_heard() const;

 private:
  struct Impl;
  SimLinkOptions options_;
  StepFunction step_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmsweep::agent
