// The SoNS brain's heartbeat (agent 0, the highest rank) as a node's tests receive it.
#pragma once

#include "swarmsweep/controllers/sons_message.hpp"

namespace swarmsweep::testing {

inline controllers::SonsMessage brain_heartbeat(std::uint8_t flags) {
  controllers::SonsMessage m;
  m.node = 0;
  m.parent = -1;
  m.sons_rank = 0xFFFFFFFFu;
  m.brain = 0;
  m.flags = flags;
  return m;
}

}  // namespace swarmsweep::testing
