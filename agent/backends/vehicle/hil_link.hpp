// Hardware in the loop, the real vehicle's side (README "Hardware in the loop"). Each control step
// it tells the world where the autopilot says the vehicle is (topic dds::topics::telemetry), takes
// the radio frames and pheromone readings that the world delivered for it, and keeps the vehicle
// safe in the virtual arena: the controller waits, hovering, until the world's run has started;
// a vehicle more than hil.leave_margin_m outside the arena, or without the world's perception for
// hil.perception_timeout_s, hovers from then on. The world only senses for the vehicle: deciding
// to hover is this agent's own.
#pragma once

#include "swarmsweep/autopilot/session.hpp"
#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/protocol/step_data.hpp"

#include <spdlog/logger.h>

#include <memory>
#include <string>

namespace swarmsweep::vehicle {

enum class HilHold { None = 0, LeftArena = 1, NoPerception = 2 };  // = msg::HoldReason

class HilLink {
 public:
  HilLink(dds::Participant& participant, const config::Scenario& scenario, int agent_id,
          std::shared_ptr<spdlog::logger> log);
  ~HilLink();

  // Once per control loop, before the controller: reads the telemetry and the world's topics,
  // and decides whether the controller may command the vehicle.
  void update(const autopilot::Session& session, autopilot::SteadyClock::time_point now);
  // The world's run has started (its first perception arrived) and nothing holds the vehicle.
  bool controller_may_run() const;
  HilHold hold() const { return hold_; }
  // The world's radio and pheromone perception since the last call, into the bundle.
  void fill(protocol::SensorBundle& bundle);
  // After the controller: publishes the telemetry with the command's sampling flag and parent.
  void publish(const autopilot::Session& session, const protocol::Command* command, std::int64_t step,
               autopilot::SteadyClock::time_point now);
  // The world reported the run finished, or the world is gone after the run started.
  bool run_over() const { return finished_ || world_lost_; }
  bool world_lost() const { return world_lost_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  HilHold hold_ = HilHold::None;
  bool finished_ = false;
  bool world_lost_ = false;
};

}  // namespace swarmsweep::vehicle
