#include "swarmsweep/world/start_placement.hpp"

#include "swarmsweep/hal/geometry.hpp"
#include "swarmsweep/world/arena_start.hpp"

#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swarmsweep::world {

namespace {
// Random sequential placement; empty when it jams before placing all n.
std::vector<UavState> try_place(const Arena& arena, const EdgeFrame& edge, const config::StartArea& area, int n,
                                hal::Random& rng) {
  const Eigen::Vector2d centre = edge.origin + (area.offset * edge.length) * edge.along;
  const double heading0 = edge.along_angle();
  std::vector<UavState> uavs;
  constexpr int kAttemptsPerUav = 2000;
  for (int i = 0; i < n; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerUav && !placed; ++attempt) {
      // The depth is drawn first: the order in which the published runs drew them.
      const double v = rng.uniform(area.inset_m, area.inset_m + area.depth_m);
      const double u = rng.uniform(-area.width_m / 2, area.width_m / 2);
      const Eigen::Vector2d p = centre + u * edge.along + v * edge.in;
      if (!arena.contains(p)) continue;  // the strip's part inside the arena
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
      s.yaw = hal::wrap_angle(heading0 + hal::deg2rad(rng.uniform(area.heading_min_deg, area.heading_max_deg)));
      uavs.push_back(s);
      placed = true;
    }
    if (!placed) return {};
  }
  return uavs;
}
}  // namespace

std::vector<UavState> decentralised_start(const Arena& arena, const config::StartArea& area, int n, hal::Random& rng) {
  const EdgeFrame edge = edge_frame(arena, area.edge);
  constexpr int kRestarts = 500;
  for (int restart = 0; restart < kRestarts; ++restart) {
    auto uavs = try_place(arena, edge, area, n, rng);
    if (static_cast<int>(uavs.size()) == n) return uavs;
  }
  std::ostringstream text;
  text << std::setprecision(3) << "config: world.start: cannot place " << n << " UAVs at least " << area.min_spacing_m
       << " m apart in the start strip's part inside the arena (" << area.width_m << " x " << area.depth_m
       << " m along edge " << edge.index << "): widen or deepen it";
  throw config::ConfigError(text.str());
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
