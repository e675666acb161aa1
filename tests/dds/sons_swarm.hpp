// The SoNS swarm in one process for tests: the world model stepped with 25 SonsControllers on
// sim::SimRobots, as the in-process runner steps its SimAgents, but with the controllers in reach
// so that the hierarchy and the brain's phase can be read; and the checks of a finished hierarchy.
#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/controllers/formation.hpp"
#include "swarmsweep/controllers/sons_sweep.hpp"
#include "swarmsweep/hal/geometry.hpp"
#include "swarmsweep/sim/sim_robot.hpp"
#include "swarmsweep/world/coverage_run.hpp"

#include <spdlog/sinks/null_sink.h>

#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <string>
#include <vector>

namespace swarmsweep {

using controllers::Formation;
using controllers::NodeRole;
using controllers::RandomWalkSweep;
using controllers::SonsController;

inline config::Scenario sons_scenario(const std::string& approach, std::uint64_t seed = 1) {
  config::Scenario s;  // the defaults: 25 agents, 40 m arena, formed start, brain_id 0
  s.approach = approach;
  s.seed = seed;
  return s;
}

// The swarm: one SonsController per agent on its own SimRobot, built as the controller factory
// builds them, stepped as SimAgent steps them.
class Swarm {
 public:
  explicit Swarm(const config::Scenario& s)
      : s_(s),
        formation_(Formation::caterpillar(s.controllers.sons.formation)),
        run_(s),
        commands_(static_cast<std::size_t>(s.agents)),
        pointers_(static_cast<std::size_t>(s.agents), nullptr) {
    auto logger = std::make_shared<spdlog::logger>("swarm", std::make_shared<spdlog::sinks::null_sink_mt>());
    for (int id = 0; id < s.agents; ++id) {
      robots_.push_back(std::make_unique<sim::SimRobot>(id, s.seed, logger));
      std::unique_ptr<controllers::SweepBehaviour> brain;
      if (s.approach == "sons-bs") {
        brain = std::make_unique<controllers::BoustrophedonSweep>(s.controllers.sons_bs, s.controllers.sons.speed_m_s,
                                                                  formation_.sampling_width());
      } else {
        auto rw = std::make_unique<RandomWalkSweep>(s.controllers.sons_rw, s.controllers.sons.speed_m_s,
                                                    formation_.max_radius());
        rw_.push_back(rw.get());
        brain = std::move(rw);
      }
      controllers_.push_back(std::make_unique<SonsController>(s.controllers.sons, std::move(brain)));
    }
  }

  // Every live agent senses the current world and decides (the world is not advanced yet).
  void think() {
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      if (!run_.world().uavs()[i].alive) {
        pointers_[i] = nullptr;
        continue;
      }
      robots_[i]->load(run_.world().bundle(i));
      if (!initialised_) controllers_[i]->init(*robots_[i]);
      controllers_[i]->step();
      commands_[i] = robots_[i]->command();
      pointers_[i] = &commands_[i];
    }
    initialised_ = true;
  }
  void advance() { run_.advance(pointers_); }

  const controllers::SonsNode& node(std::size_t i) const { return controllers_[i]->node(); }
  const protocol::Command& command(std::size_t i) const { return commands_[i]; }
  const RandomWalkSweep& rw(std::size_t i) const { return *rw_.at(i); }
  const Formation& formation() const { return formation_; }
  world::CoverageRun& run() { return run_; }
  const world::World& world() const { return run_.world(); }
  std::size_t size() const { return robots_.size(); }

 private:
  config::Scenario s_;
  Formation formation_;
  world::CoverageRun run_;
  std::vector<std::unique_ptr<sim::SimRobot>> robots_;
  std::vector<std::unique_ptr<SonsController>> controllers_;
  std::vector<RandomWalkSweep*> rw_;
  std::vector<protocol::Command> commands_;
  std::vector<const protocol::Command*> pointers_;
  bool initialised_ = false;
};

inline long total_visits(const world::World& w) {
  const auto v = w.coverage().arena_visits();
  return std::accumulate(v.begin(), v.end(), 0L);
}

// Steps the swarm until the brain (agent 0) sets off; returns that step, or -1 after max_steps.
inline std::int64_t run_until_go(Swarm& swarm, int max_steps) {
  for (int k = 0; k < max_steps; ++k) {
    swarm.think();
    if (swarm.node(0).go()) return swarm.world().step();
    swarm.advance();
  }
  return -1;
}

// What is wrong with the hierarchy against the target formation: every node held exactly once,
// each agent's parent holding the formation parent of its node and listing it as its child on it,
// agent 0 the only brain. Empty when the hierarchy is the formation.
inline std::vector<std::string> hierarchy_problems(const Swarm& swarm) {
  const auto& f = swarm.formation();
  std::vector<std::string> problems;
  std::set<int> held;
  for (std::size_t i = 0; i < swarm.size(); ++i) {
    const auto& n = swarm.node(i);
    const std::string who = "agent " + std::to_string(i) + " (node " + std::to_string(n.node()) + ", parent " +
                            std::to_string(n.parent()) + "): ";
    if (n.node() < 0 || n.node() >= f.size()) {
      problems.push_back(who + "holds no node");
      continue;
    }
    if (!held.insert(n.node()).second) problems.push_back(who + "node held twice");
    if (n.is_brain() != (i == 0)) problems.push_back(who + (i == 0 ? "is not the brain" : "is a brain"));
    if (i == 0 || n.parent() < 0 || n.parent() >= static_cast<int>(swarm.size())) continue;
    const auto& parent = swarm.node(static_cast<std::size_t>(n.parent()));
    if (parent.node() != f.node(n.node()).parent) problems.push_back(who + "parent holds the wrong node");
    const auto children = parent.child_nodes();
    const auto it = children.find(static_cast<int>(i));
    if (it == children.end() || it->second != n.node()) problems.push_back(who + "parent does not list it on its node");
  }
  return problems;
}

// The largest horizontal distance of any UAV from its target pose around the brain's pose.
inline double worst_pose_error_m(const Swarm& swarm) {
  const auto& f = swarm.formation();
  const auto& uavs = swarm.world().uavs();
  const Eigen::Vector2d brain = uavs[0].position.head<2>();
  double worst = 0;
  for (std::size_t i = 0; i < swarm.size(); ++i) {
    const int node = swarm.node(i).node();
    if (node < 0) return std::numeric_limits<double>::infinity();
    const Eigen::Vector2d target = brain + hal::rotate(f.offset_from(0, node), uavs[0].yaw);
    worst = std::max(worst, (uavs[i].position.head<2>() - target).norm());
  }
  return worst;
}

}  // namespace swarmsweep
