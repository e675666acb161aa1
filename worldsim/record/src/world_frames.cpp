#include "swarmsweep/record/world_frames.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::record {

Header header_of(const world::World& w, const std::string& approach, std::uint64_t seed) {
  Header h;
  h.agents = static_cast<int>(w.size());
  h.period_s = w.period_s();
  h.approach = approach;
  h.seed = seed;
  for (const auto& v : w.arena().vertices()) h.arena.push_back({v.x(), v.y()});
  const auto& g = w.coverage();
  h.nx = g.nx();
  h.ny = g.ny();
  h.origin_x = g.origin().x();
  h.origin_y = g.origin().y();
  h.cell_m = g.cell_m();
  h.inside.resize(static_cast<std::size_t>(h.nx) * h.ny);
  for (int iy = 0; iy < h.ny; ++iy) {
    for (int ix = 0; ix < h.nx; ++ix) h.inside[static_cast<std::size_t>(iy) * h.nx + ix] = g.in_arena({ix, iy});
  }
  h.arena_cells = static_cast<std::uint32_t>(g.arena_cells());
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w.is_real(i)) h.real_vehicles.push_back(static_cast<int>(i));
  }
  return h;
}

Frame frame_of(const world::World& w) {
  Frame f;
  fill_frame(w, f);
  return f;
}

void fill_frame(const world::World& w, Frame& f) {
  f.step = w.step();
  f.covered_cells = static_cast<std::uint32_t>(w.coverage().covered_cells());
  f.uavs.resize(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    const auto& s = w.uavs()[i];
    auto& u = f.uavs[i];
    u.x = quantise(s.position.x(), kMetresPerUnit);
    u.y = quantise(s.position.y(), kMetresPerUnit);
    u.z = quantise(s.position.z(), kMetresPerUnit);
    // The world keeps yaw wrapped already; remainder() leaves such a yaw as it is, exactly.
    const bool wrapped = s.yaw > -M_PI && s.yaw < M_PI;
    u.yaw = quantise(wrapped ? s.yaw : std::remainder(s.yaw, 2 * M_PI), kRadiansPerUnit);
    u.flags = (s.alive ? kAlive : 0) | (w.sampling(i) ? kSampling : 0);
    u.broadcast_range = 0;
    double range = 0;
    for (const auto& b : w.broadcasts(i)) range = std::max(range, b.range);
    if (s.alive && !w.broadcasts(i).empty()) {
      u.flags |= kBroadcast;
      u.broadcast_range = range_units(range);
    }
    u.parent = s.alive ? w.parent(i) : -1;
  }
  f.counted_cells.assign(w.counted_cells().begin(), w.counted_cells().end());
}

}  // namespace swarmsweep::record
