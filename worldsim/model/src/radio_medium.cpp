#include "swarmsweep/world/radio_medium.hpp"

#include "swarmsweep/world/norm_bound.hpp"

#include "swarmsweep/world/sensors.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::world {

std::vector<std::vector<protocol::ReceivedMessage>> deliver(
    const std::vector<std::vector<protocol::Broadcast>>& outboxes, const std::vector<UavState>& uavs,
    const RadioSettings& settings, hal::Random& rng, const SpatialGrid* grid) {
  std::vector<std::vector<protocol::ReceivedMessage>> inboxes;
  deliver(outboxes, uavs, settings, rng, grid, inboxes);
  return inboxes;
}

void deliver(const std::vector<std::vector<protocol::Broadcast>>& outboxes, const std::vector<UavState>& uavs,
             const RadioSettings& settings, hal::Random& rng, const SpatialGrid* grid,
             std::vector<std::vector<protocol::ReceivedMessage>>& inboxes,
             const std::vector<hal::Rotation>* receiver_frames) {
  inboxes.resize(uavs.size());
  thread_local std::vector<std::size_t> used;  // messages in inboxes[r] so far; the rest is old storage
  used.assign(uavs.size(), 0);
  const std::vector<std::size_t> everyone = grid ? std::vector<std::size_t>{} : all_ids(uavs.size());
  thread_local std::vector<std::size_t> near;
  thread_local RememberedBound in_range;
  for (std::size_t s = 0; s < outboxes.size() && s < uavs.size(); ++s) {
    if (!uavs[s].alive) continue;
    for (const auto& message : outboxes[s]) {
      const double range = std::min(message.range, settings.max_range_m);
      if (std::isnan(range)) continue;  // a NaN range reaches no one
      const NormBound& reaches = in_range.of(range);
      // Receivers in id order only for the loss draws' order: each inbox fills in sender order.
      if (grid) grid->candidates(uavs[s].position.head<2>(), range, near, settings.loss_probability > 0);
      for (const std::size_t r : grid ? near : everyone) {
        if (r == s || !uavs[r].alive) continue;
        const Eigen::Vector3d rel = uavs[s].position - uavs[r].position;
        if (reaches.exceeds(rel.squaredNorm())) continue;
        if (settings.loss_probability > 0 && rng.bernoulli(settings.loss_probability)) continue;
        if (used[r] >= protocol::kMaxInbox) continue;
        auto& inbox = inboxes[r];
        if (used[r] == inbox.size()) inbox.emplace_back();
        protocol::ReceivedMessage& m = inbox[used[r]++];
        m.sender = static_cast<std::int32_t>(s);
        m.payload.assign(message.payload.begin(), message.payload.end());
        m.has_position = settings.sender_position;
        m.position = {};
        if (settings.sender_position) {
          const Eigen::Vector3d b = receiver_frames ? to_body(rel, (*receiver_frames)[r]) : to_body(rel, uavs[r].yaw);
          m.position = {b.x(), b.y(), b.z()};
        }
      }
    }
  }
  for (std::size_t r = 0; r < uavs.size(); ++r) inboxes[r].resize(used[r]);
}

}  // namespace swarmsweep::world
