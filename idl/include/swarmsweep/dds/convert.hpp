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

}  // namespace swarmsweep::dds
