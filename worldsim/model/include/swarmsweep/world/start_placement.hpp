#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/hal/random.hpp"
#include "swarmsweep/world/uav_model.hpp"

#include <vector>

namespace swarmsweep::world {

// The decentralised methods' start: n UAVs uniformly at random in the start area, at least
// min_spacing_m apart, headings uniform in [heading_min_deg, heading_max_deg].
// Throws std::runtime_error when the area cannot hold them.
std::vector<UavState> decentralised_start(const config::StartArea& area, int n, hal::Random& rng);

}  // namespace swarmsweep::world
