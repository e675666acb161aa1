#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/controllers/formation.hpp"
#include "swarmsweep/hal/random.hpp"
#include "swarmsweep/world/arena.hpp"
#include "swarmsweep/world/uav_model.hpp"

#include <vector>

namespace swarmsweep::world {

// The decentralised methods' start: n UAVs uniformly at random in the start strip's part inside
// the arena, at least min_spacing_m apart, headings uniform in [heading_min_deg, heading_max_deg]
// from the edge's direction. Throws config::ConfigError when the strip cannot hold them.
std::vector<UavState> decentralised_start(const Arena& arena, const config::StartArea& area, int n, hal::Random& rng);

// SoNS's formed start: agent i on formation node i, the brain (node 0) at `brain` with heading
// `yaw`. Throws std::runtime_error when there are more agents than nodes.
std::vector<UavState> formed_start(const controllers::Formation& formation, const Eigen::Vector2d& brain, double yaw,
                                   int n);

}  // namespace swarmsweep::world
