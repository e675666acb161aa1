// Where a run starts, worked out from the arena (config::StartArea, config::SonsStart): a strip
// along an edge for the decentralised methods, a line along an edge for the formed SoNS starts.
#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/controllers/formation.hpp"
#include "swarmsweep/hal/random.hpp"
#include "swarmsweep/world/arena.hpp"

#include <string>

namespace swarmsweep::world {

// An edge's frame: `origin` its first vertex, `along` towards its second, `in` into the arena.
struct EdgeFrame {
  std::size_t index = 0;
  Eigen::Vector2d origin{0, 0}, along{1, 0}, in{0, 1};
  double length = 0;
  double along_angle() const { return std::atan2(along.y(), along.x()); }
};

// The edge named by `spec` (south | north | east | west | longest | an index, as the config reads it).
EdgeFrame edge_frame(const Arena& arena, const std::string& spec);

struct FormedPose {
  Eigen::Vector2d brain{0, 0};
  double yaw = 0;
};

// The formed SoNS start of `approach` (sons-bs, sons-rw, sons-arw). Throws config::ConfigError,
// naming the key, when a node would come out less than sons_start.inset_m inside the arena.
// `shift_left`: SoNS-BS's shift direction; its line starts at the other end of the edge. Only the
// first `agents` nodes are placed, and checked.
FormedPose formed_pose(const Arena& arena, const controllers::Formation& formation, const config::SonsStart& start,
                       const std::string& approach, bool shift_left, int agents, hal::Random& rng);

}  // namespace swarmsweep::world
