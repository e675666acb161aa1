#include "swarmsweep/world/radio_medium.hpp"

#include "swarmsweep/world/sensors.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::world {

std::vector<std::vector<protocol::ReceivedMessage>> deliver(
    const std::vector<std::vector<protocol::Broadcast>>& outboxes, const std::vector<UavState>& uavs,
    const RadioSettings& settings, hal::Random& rng, const SpatialGrid* grid) {
  std::vector<std::vector<protocol::ReceivedMessage>> inboxes(uavs.size());
  const std::vector<std::size_t> everyone = grid ? std::vector<std::size_t>{} : all_ids(uavs.size());
  std::vector<std::size_t> near;
  for (std::size_t s = 0; s < outboxes.size() && s < uavs.size(); ++s) {
    if (!uavs[s].alive) continue;
    for (const auto& message : outboxes[s]) {
      const double range = std::min(message.range, settings.max_range_m);
      if (std::isnan(range)) continue;  // a NaN range reaches no one
      if (grid) grid->candidates(uavs[s].position.head<2>(), range, near);
      for (const std::size_t r : grid ? near : everyone) {
        if (r == s || !uavs[r].alive) continue;
        const Eigen::Vector3d rel = uavs[s].position - uavs[r].position;
        if (rel.norm() > range) continue;
        if (settings.loss_probability > 0 && rng.bernoulli(settings.loss_probability)) continue;
        if (inboxes[r].size() >= protocol::kMaxInbox) continue;
        protocol::ReceivedMessage m;
        m.sender = static_cast<std::int32_t>(s);
        m.payload = message.payload;
        if (settings.sender_position) {
          const Eigen::Vector3d b = to_body(rel, uavs[r].yaw);
          m.has_position = true;
          m.position = {b.x(), b.y(), b.z()};
        }
        inboxes[r].push_back(std::move(m));
      }
    }
  }
  return inboxes;
}

}  // namespace swarmsweep::world
