// The real vehicle's non-flight devices over DDS: the latest boundary, obstacle and neighbour
// perception published for this agent by its perception processes, and the radio between agents'
// companion computers (topics and their contract: idl/swarmsweep.idl, README "Real vehicle").
#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/protocol/step_data.hpp"

#include <memory>

namespace swarmsweep::vehicle {

class PerceptionLink {
 public:
  // agents: the swarm's size; the radio listens on every other agent's topic (dds::topics::radio),
  // unless !radio_from_peers (hardware in the loop: the world delivers, HilLink reads).
  PerceptionLink(dds::Participant& participant, int agent_id, int agents, const config::VehicleDevices& devices,
                 double max_age_s, bool radio_from_peers = true);
  ~PerceptionLink();

  // Fills the bundle's perception and inbox from what has arrived (stale perception = nothing seen).
  void fill(protocol::SensorBundle& bundle, double now_s);
  void broadcast(const std::vector<protocol::Broadcast>& outbox, double now_s);
  std::uint64_t stale_samples() const { return stale_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t stale_ = 0;
};

double wall_clock_s();  // system clock, s since 1970: the perception stamps' clock

}  // namespace swarmsweep::vehicle
