#pragma once

#include "swarmsweep/hal/geometry.hpp"
#include "swarmsweep/hal/random.hpp"
#include "swarmsweep/protocol/step_data.hpp"
#include "swarmsweep/world/spatial_grid.hpp"
#include "swarmsweep/world/uav_model.hpp"

#include <vector>

namespace swarmsweep::world {

struct RadioSettings {
  double max_range_m = 10;
  double loss_probability = 0;
  bool sender_position = false;
};

// Delivers every live sender's broadcasts to every other live UAV within the message's range
// (capped at max_range_m, 3-D distance), in order of sender id then message order. Loss draws come
// from `rng` in that same order, so delivery is deterministic for a given stream. With `grid`
// (built on `uavs`), only the UAVs near each sender are looked at: the same result, faster.
std::vector<std::vector<protocol::ReceivedMessage>> deliver(
    const std::vector<std::vector<protocol::Broadcast>>& outboxes, const std::vector<UavState>& uavs,
    const RadioSettings& settings, hal::Random& rng, const SpatialGrid* grid = nullptr);
// The same into `inboxes`, whose messages' storage is reused. `receiver_frames` (with sender
// positions on): each UAV's rotation by -yaw, so that it is not recomputed for every message heard.
void deliver(const std::vector<std::vector<protocol::Broadcast>>& outboxes, const std::vector<UavState>& uavs,
             const RadioSettings& settings, hal::Random& rng, const SpatialGrid* grid,
             std::vector<std::vector<protocol::ReceivedMessage>>& inboxes,
             const std::vector<hal::Rotation>* receiver_frames = nullptr);

}  // namespace swarmsweep::world
