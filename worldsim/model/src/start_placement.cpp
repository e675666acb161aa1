#include "swarmsweep/world/start_placement.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <stdexcept>
#include <string>

namespace swarmsweep::world {

namespace {
// Random sequential placement; empty when it jams before placing all n.
std::vector<UavState> try_place(const config::StartArea& area, int n, hal::Random& rng) {
  std::vector<UavState> uavs;
  constexpr int kAttemptsPerUav = 2000;
  for (int i = 0; i < n; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerUav && !placed; ++attempt) {
      const Eigen::Vector2d p(rng.uniform(area.x_min, area.x_max), rng.uniform(area.y_min, area.y_max));
      bool clear = true;
      for (const auto& u : uavs) {
        if ((u.position.head<2>() - p).norm() < area.min_spacing_m) {
          clear = false;
          break;
        }
      }
      if (!clear) continue;
      UavState s;
      s.position = {p.x(), p.y(), area.altitude_m};
      s.yaw = hal::wrap_angle(hal::deg2rad(rng.uniform(area.heading_min_deg, area.heading_max_deg)));
      uavs.push_back(s);
      placed = true;
    }
    if (!placed) return {};
  }
  return uavs;
}
}  // namespace

std::vector<UavState> decentralised_start(const config::StartArea& area, int n, hal::Random& rng) {
  constexpr int kRestarts = 500;
  for (int restart = 0; restart < kRestarts; ++restart) {
    auto uavs = try_place(area, n, rng);
    if (static_cast<int>(uavs.size()) == n) return uavs;
  }
  throw std::runtime_error("cannot place " + std::to_string(n) + " UAVs at least " +
                           std::to_string(area.min_spacing_m) + " m apart in the start area");
}

std::vector<UavState> formed_start(const controllers::Formation& formation, const Eigen::Vector2d& brain, double yaw,
                                   int n) {
  if (n > formation.size()) {
    throw std::runtime_error("a formed SoNS start has " + std::to_string(formation.size()) + " places, not " +
                             std::to_string(n));
  }
  std::vector<UavState> uavs;
  for (int i = 0; i < n; ++i) {
    UavState s;
    const Eigen::Vector2d p = brain + hal::rotate(formation.offset_from(0, i), yaw);
    s.position = {p.x(), p.y(), formation.node(i).altitude};
    s.yaw = hal::wrap_angle(yaw);
    uavs.push_back(s);
  }
  return uavs;
}

}  // namespace swarmsweep::world
