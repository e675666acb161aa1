#include "swarmsweep/world/coverage_run.hpp"

#include "swarmsweep/world/metrics.hpp"
#include "swarmsweep/world/start_placement.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::world {

namespace {
constexpr std::uint64_t kPlacementStream = 0xFFFF'FFFF'0000'0002ULL;
}

std::vector<UavState> start_poses(const config::Scenario& s) {
  auto rng = hal::Random::derive(s.seed, kPlacementStream);
  return decentralised_start(s.world.start, s.agents, rng);
}

CoverageRun::CoverageRun(const config::Scenario& scenario)
    : s_(scenario),
      world_(config::resolved_world(scenario), scenario.period_s(), start_poses(scenario), scenario.seed),
      max_steps_(static_cast<std::int64_t>(std::ceil(scenario.world.max_time_s / scenario.period_s() - 1e-9))) {
  coverage_.push_back({0, 0, world_.coverage().covered_fraction()});
}

bool CoverageRun::finished() const {
  return cct_steps_.has_value() || world_.step() >= max_steps_ || world_.live_count() == 0;
}

void CoverageRun::advance(const std::vector<const protocol::Command*>& commands) {
  world_.advance(commands);
  const auto& grid = world_.coverage();
  coverage_.push_back({world_.time_s(), world_.step(), grid.covered_fraction()});
  if (!cct_steps_ && grid.complete()) {
    cct_steps_ = world_.step();
    tcu_ = total_uniformity(grid);
    lcu_ = local_uniformity(grid, world_.arena(), s_.world.region_m);
  }
}

void CoverageRun::fail_agent(int id, const std::string& reason) {
  if (failed(id)) return;
  failed_.push_back({id, world_.step(), reason});
  world_.remove_uav(static_cast<std::size_t>(id));
}

bool CoverageRun::failed(int id) const {
  return std::any_of(failed_.begin(), failed_.end(), [&](const auto& f) { return f.id == id; });
}

RunRecord CoverageRun::record() const {
  RunRecord r;
  r.approach = s_.approach;
  r.seed = s_.seed;
  r.agents = s_.agents;
  r.period_s = s_.period_s();
  r.paper_step_s = s_.controllers.paper_step_s;
  r.completed = cct_steps_.has_value();
  const auto& grid = world_.coverage();
  if (cct_steps_) {
    r.cct_steps = *cct_steps_;
    r.cct_s = static_cast<double>(*cct_steps_) * s_.period_s();
    r.tcu = tcu_;
    r.lcu = lcu_;
  } else {
    r.tcu = total_uniformity(grid);
    r.lcu = local_uniformity(grid, world_.arena(), s_.world.region_m);
  }
  r.covered_fraction = grid.covered_fraction();
  r.steps = world_.step();
  r.time_s = world_.time_s();
  r.stats = world_.stats();
  r.failed = failed_;
  r.coverage = coverage_;
  for (int iy = 0; iy < grid.ny(); ++iy) {
    for (int ix = 0; ix < grid.nx(); ++ix) {
      if (!grid.in_arena({ix, iy})) continue;
      const auto c = grid.cell_centre({ix, iy});
      r.cells.push_back({c.x(), c.y(), grid.visits({ix, iy})});
    }
  }
  return r;
}

}  // namespace swarmsweep::world
