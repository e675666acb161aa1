#include "swarmsweep/world/coverage_run.hpp"

#include "swarmsweep/controllers/controller_factory.hpp"
#include "swarmsweep/controllers/formation.hpp"
#include "swarmsweep/hal/geometry.hpp"
#include "swarmsweep/world/arena_start.hpp"
#include "swarmsweep/world/metrics.hpp"
#include "swarmsweep/world/start_placement.hpp"
#include "swarmsweep/world/world.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::world {

namespace {
constexpr std::uint64_t kPlacementStream = 0xFFFF'FFFF'0000'0002ULL;
}

namespace {
std::vector<UavState> simulated_start(const config::Scenario& s) {
  auto rng = hal::Random::derive(s.seed, kPlacementStream);
  const Arena arena = make_arena(s.world);
  if (!controllers::is_sons(s.approach) || !s.world.sons_start.formed) {
    return decentralised_start(arena, s.world.start, s.agents, rng);
  }
  const auto formation = controllers::Formation::caterpillar(s.controllers.sons.formation);
  const auto pose = formed_pose(arena, formation, s.world.sons_start, s.approach, s.controllers.sons_bs.shift_left, s.agents, rng);
  return formed_start(formation, pose.brain, pose.yaw, s.agents);
}
}  // namespace

std::vector<UavState> start_poses(const config::Scenario& s) {
  auto poses = simulated_start(s);
  for (const auto& v : s.hil.vehicles) {
    if (!v.has_pose()) continue;
    auto& u = poses[static_cast<std::size_t>(v.id)];
    u.position.x() = *v.x;
    u.position.y() = *v.y;
    u.yaw = hal::wrap_angle(hal::deg2rad(*v.heading_deg));
  }
  return poses;
}

ArenaPose hil_start_pose(const config::Scenario& s, int id) {
  const auto poses = start_poses(s);
  const auto& u = poses.at(static_cast<std::size_t>(id));
  return {u.position.x(), u.position.y(), u.yaw};
}

CoverageRun::CoverageRun(const config::Scenario& scenario)
    : s_(scenario),
      world_(config::resolved_world(scenario), scenario.period_s(), start_poses(scenario), scenario.seed),
      max_steps_(static_cast<std::int64_t>(std::ceil(scenario.world.max_time_s / scenario.period_s() - 1e-9))) {
}

bool CoverageRun::finished() const {
  return cct_steps_.has_value() || world_.step() >= max_steps_ || world_.live_count() == 0;
}

void CoverageRun::advance(const std::vector<const protocol::Command*>& commands) {
  // The run's clock starts with the first sampling: set-up steps (e.g. SoNS forming its
  // hierarchy) are not recorded, as in the paper.
  if (!record_start_) {
    const bool sampling = std::any_of(commands.begin(), commands.end(), [](const auto* c) { return c && c->sampling; });
    if (sampling) {
      record_start_ = world_.step();
      coverage_.push_back({0, 0, world_.coverage().covered_fraction()});
    }
  }
  world_.advance(commands);
  const auto& grid = world_.coverage();
  if (record_start_) {
    const std::int64_t recorded = world_.step() - *record_start_;
    coverage_.push_back({static_cast<double>(recorded) * s_.period_s(), recorded, grid.covered_fraction()});
    if (!cct_steps_ && grid.complete()) {
      cct_steps_ = recorded;
      tcu_ = total_uniformity(grid);
      lcu_ = local_uniformity(grid, world_.arena(), s_.world.region_m);
    }
  }
  if (on_step) on_step(world_);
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
  r.setup_steps = record_start_.value_or(world_.step());
  r.steps = world_.step() - r.setup_steps;
  r.time_s = static_cast<double>(r.steps) * s_.period_s();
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
