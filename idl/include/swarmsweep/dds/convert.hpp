// Lossless conversion between the plain lockstep structs and their DDS wire form.
#pragma once

#include "swarmsweep.h"
#include "swarmsweep/protocol/step_data.hpp"

namespace swarmsweep::dds {

// Throws std::length_error when a bundle or command exceeds the caps of step_data.hpp.
void to_wire(const protocol::SensorBundle& in, msg::SensorStep& out);
protocol::SensorBundle from_wire(const msg::SensorStep& in);
void to_wire(const protocol::Command& in, msg::CommandStep& out);
protocol::Command from_wire(const msg::CommandStep& in);

// Hardware in the loop: the world's virtual perception of a real vehicle, on the perception
// topics its agent reads, stamped with the time of the telemetry it was sensed from.
struct PerceptionSamples {
  msg::BoundaryPerception boundary;
  msg::ObstaclePerception obstacles;
  msg::NeighbourPerception neighbours;
  msg::RadioInbox radio;
  msg::PheromonePerception pheromone;
};
void to_perception(const protocol::SensorBundle& in, double stamp_s, PerceptionSamples& out);
std::vector<protocol::ReceivedMessage> inbox_of(const msg::RadioInbox& in);

}  // namespace swarmsweep::dds
