// Whole-swarm SoNS checks in one process (SPEC section 6 "SoNS", "SoNS-BS", "SoNS-RW"): the world
// model stepped with 25 SonsControllers on sim::SimRobots, as the in-process runner steps its
// SimAgents, but with the controllers in reach so that the hierarchy and the brain's phase can be
// read. Lives with the DDS tests only because this executable links the sim backend.
#include "inprocess_runner.hpp"
#include "swarmsweep/controllers/formation.hpp"
#include "swarmsweep/controllers/sons_sweep.hpp"
#include "swarmsweep/hal/geometry.hpp"
#include "swarmsweep/sim/sim_robot.hpp"
#include "swarmsweep/world/coverage_run.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <set>

namespace swarmsweep {
namespace {

using controllers::Formation;
using controllers::NodeRole;
using controllers::RandomWalkSweep;
using controllers::SonsController;

config::Scenario sons_scenario(const std::string& approach, std::uint64_t seed = 1) {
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

long total_visits(const world::World& w) {
  const auto v = w.coverage().arena_visits();
  return std::accumulate(v.begin(), v.end(), 0L);
}

// ---------------------------------------------------------------- the formed start's hierarchy

class FormedStart : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    swarm_ = new Swarm(sons_scenario("sons-bs"));
    for (int k = 0; k < 600; ++k) {
      swarm_->think();
      if (swarm_->node(0).go()) {
        settle_steps_ = swarm_->world().step();
        break;
      }
      swarm_->advance();
    }
    std::cout << "[ SoNS     ] formed start settled, brain go() at control step " << settle_steps_ << "\n";
  }
  static void TearDownTestSuite() {
    delete swarm_;
    swarm_ = nullptr;
  }
  void SetUp() override {
    RecordProperty("settle_steps", std::to_string(settle_steps_));
    ASSERT_GE(settle_steps_, 0) << "the brain never set off within 600 steps";
  }

  static Swarm* swarm_;
  static std::int64_t settle_steps_;
};
Swarm* FormedStart::swarm_ = nullptr;
std::int64_t FormedStart::settle_steps_ = -1;

TEST_F(FormedStart, SettlesWellBeforeTheStartTimeout) {
  EXPECT_LT(settle_steps_, 600);  // 60 s: SonsParams::start_timeout_s at 10 Hz
  EXPECT_GT(settle_steps_, 0);
}

TEST_F(FormedStart, ExactlyOneBrainAndItIsAgentZero) {
  std::vector<int> brains;
  for (std::size_t i = 0; i < swarm_->size(); ++i) {
    if (swarm_->node(i).is_brain()) brains.push_back(static_cast<int>(i));
  }
  EXPECT_EQ(brains, std::vector<int>{0});
  EXPECT_EQ(swarm_->node(0).node(), 0);
  EXPECT_EQ(swarm_->node(0).parent(), -1);
  EXPECT_EQ(swarm_->node(0).subtree_count(), 25);
}

TEST_F(FormedStart, EveryNodeHeldOnceAndItsParentNodeHeldByItsParent) {
  const auto& f = swarm_->formation();
  std::set<int> held;
  for (std::size_t i = 0; i < swarm_->size(); ++i) {
    const auto& n = swarm_->node(i);
    SCOPED_TRACE(::testing::Message() << "agent " << i << " node " << n.node() << " parent " << n.parent());
    ASSERT_GE(n.node(), 0);
    ASSERT_LT(n.node(), f.size());
    EXPECT_TRUE(held.insert(n.node()).second) << "node held twice";
    if (i == 0) continue;
    ASSERT_GE(n.parent(), 0);
    ASSERT_LT(n.parent(), static_cast<int>(swarm_->size()));
    const auto& parent = swarm_->node(static_cast<std::size_t>(n.parent()));
    EXPECT_EQ(parent.node(), f.node(n.node()).parent);
    // The parent agrees: it lists this agent as its child on this node.
    const auto children = parent.child_nodes();
    const auto it = children.find(static_cast<int>(i));
    ASSERT_NE(it, children.end());
    EXPECT_EQ(it->second, n.node());
  }
  EXPECT_EQ(held.size(), 25u);
}

TEST_F(FormedStart, TheTreeIsTheCaterpillarByRole) {
  const auto& f = swarm_->formation();
  std::map<NodeRole, int> roles;
  std::map<int, int> children;  // agent -> number of children
  for (std::size_t i = 0; i < swarm_->size(); ++i) {
    roles[f.node(swarm_->node(i).node()).role]++;
    if (swarm_->node(i).parent() >= 0) children[swarm_->node(i).parent()]++;
  }
  EXPECT_EQ(roles[NodeRole::Brain], 1);
  EXPECT_EQ(roles[NodeRole::Supervisor], 4);
  EXPECT_EQ(roles[NodeRole::Sampling], 20);
  for (std::size_t i = 0; i < swarm_->size(); ++i) {
    const int node = swarm_->node(i).node();
    const int expected = static_cast<int>(f.children(node).size());  // brain 6, S2/S3 5, S1/S4 4, sampling 0
    EXPECT_EQ(children[static_cast<int>(i)], expected) << "agent " << i << " node " << node;
  }
}

TEST_F(FormedStart, EveryUavWithinTenCentimetresOfItsTargetPose) {
  const auto& f = swarm_->formation();
  const auto& uavs = swarm_->world().uavs();
  const Eigen::Vector2d brain = uavs[0].position.head<2>();
  const double yaw = uavs[0].yaw;
  double worst = 0;
  for (std::size_t i = 0; i < swarm_->size(); ++i) {
    const int node = swarm_->node(i).node();
    const Eigen::Vector2d target = brain + hal::rotate(f.offset_from(0, node), yaw);
    const double horizontal = (uavs[i].position.head<2>() - target).norm();
    const double vertical = std::abs(uavs[i].position.z() - f.node(node).altitude);
    worst = std::max({worst, horizontal, vertical});
    EXPECT_LT(horizontal, 0.1) << "agent " << i << " node " << node;
    EXPECT_LT(vertical, 0.1) << "agent " << i << " node " << node;
    EXPECT_LT(std::abs(hal::rad2deg(hal::wrap_angle(uavs[i].yaw - yaw))), 2.0) << "agent " << i;
  }
  std::cout << "[ SoNS     ] worst pose error at go: " << worst << " m\n";
}

// Spawned in formation, every agent already sits on its node (agent i on node i): the min-cost
// allocation by distance keeps it there (cost 0), so nobody needs to change places.
TEST_F(FormedStart, MinCostAllocationKeepsEveryAgentOnItsSpawnNode) {
  std::vector<std::string> moved;
  for (std::size_t i = 0; i < swarm_->size(); ++i) {
    if (swarm_->node(i).node() != static_cast<int>(i)) {
      moved.push_back("agent " + std::to_string(i) + " -> node " + std::to_string(swarm_->node(i).node()));
    }
  }
  std::string list;
  for (const auto& m : moved) list += (list.empty() ? "" : ", ") + m;
  EXPECT_TRUE(moved.empty()) << moved.size() << " agents allocated away from their spawn node: " << list;
}

TEST_F(FormedStart, NobodySamplesBeforeGo) {
  EXPECT_EQ(swarm_->run().record().setup_steps, swarm_->world().step());  // the recording has not started
  EXPECT_FALSE(swarm_->run().record().cct_steps.has_value());
  EXPECT_EQ(total_visits(swarm_->world()), 0);
}

// ---------------------------------------------------------------- SoNS-BS: the whole run

TEST(SonsBsRun, EveryCellVisitedExactlyOnceAndTheCctIsDeterministic) {
  const auto a = inproc::run_inprocess(sons_scenario("sons-bs", 1));
  const auto b = inproc::run_inprocess(sons_scenario("sons-bs", 2));
  for (const auto* r : {&a, &b}) {
    SCOPED_TRACE(::testing::Message() << "seed " << r->seed);
    ASSERT_TRUE(r->completed);
    EXPECT_TRUE(r->failed.empty());
    EXPECT_EQ(r->cells.size(), 1600u);
    int not_once = 0;
    for (const auto& c : r->cells) not_once += c.visits != 1;
    EXPECT_EQ(not_once, 0) << "cells not visited exactly once";
    EXPECT_EQ(r->tcu, 0.0);
    EXPECT_EQ(r->lcu, 0.0);
  }
  ASSERT_TRUE(a.cct_steps && b.cct_steps);
  EXPECT_EQ(*a.cct_steps, *b.cct_steps);
  const double paper_steps = *a.cct_s / a.paper_step_s;
  std::cout << "[ SoNS-BS  ] CCT " << *a.cct_steps << " control steps (" << *a.cct_s << " s, " << paper_steps
            << " paper steps at " << a.paper_step_s << " s) vs the paper's 2614 steps; set-up " << a.setup_steps
            << " steps; closest two UAVs " << a.stats.min_separation_m << " m\n";
  RecordProperty("cct_steps", std::to_string(*a.cct_steps));
  RecordProperty("cct_paper_steps", std::to_string(paper_steps));
  RecordProperty("paper_cct_steps", "2614");
}

// ---------------------------------------------------------------- SoNS-RW: the whole run

struct RwRunStats {
  bool completed = false;
  std::int64_t steps = 0;
  int align_steps = 0, prepare_steps = 0, all_off_steps = 0;
  int fast_sampling_end = 0;       // a sampling UAV with payload on faster than 1.01 m/s after its step
  int fast_sampling_start = 0;     // ... at the start of its step
  int fast_while_aligning = 0;     // the same, while the brain aligns
  int visits_while_all_off = 0;    // visits counted in steps with every payload off
  int visits_while_preparing = 0;  // visits counted in steps in which the brain prepares
  int sampling_while_preparing = 0;  // UAV-steps with payload on while the brain prepares
  double fastest_sampling = 0, fastest_aligning = 0;
};

RwRunStats fly_rw(std::uint64_t seed) {
  Swarm swarm(sons_scenario("sons-rw", seed));
  const auto& f = swarm.formation();
  RwRunStats st;
  const double limit = 1.01;
  while (!swarm.run().finished()) {
    swarm.think();
    const auto phase = swarm.rw(0).phase();
    const bool brain_going = swarm.node(0).is_brain() && swarm.node(0).go();
    const bool aligning = brain_going && phase == RandomWalkSweep::Phase::Align;
    const bool preparing = brain_going && phase == RandomWalkSweep::Phase::Prepare;
    st.align_steps += aligning;
    st.prepare_steps += preparing;
    bool any_on = false;
    std::vector<std::size_t> sampling;
    for (std::size_t i = 0; i < swarm.size(); ++i) {
      if (!swarm.command(i).sampling) continue;
      any_on = true;
      sampling.push_back(i);
      const int node = swarm.node(i).node();
      EXPECT_TRUE(node >= 0 && f.node(node).role == NodeRole::Sampling) << "agent " << i << " samples";
      const double v = swarm.world().uavs()[i].velocity.head<2>().norm();
      st.fast_sampling_start += v > limit;
    }
    st.sampling_while_preparing += preparing ? static_cast<int>(sampling.size()) : 0;
    st.all_off_steps += !any_on;
    const long before = total_visits(swarm.world());
    swarm.advance();
    const long counted = total_visits(swarm.world()) - before;
    if (!any_on) st.visits_while_all_off += static_cast<int>(counted);
    if (preparing) st.visits_while_preparing += static_cast<int>(counted);
    for (std::size_t i : sampling) {
      const double v = swarm.world().uavs()[i].velocity.head<2>().norm();
      st.fastest_sampling = std::max(st.fastest_sampling, v);
      st.fast_sampling_end += v > limit;
      if (aligning) {
        st.fastest_aligning = std::max(st.fastest_aligning, v);
        st.fast_while_aligning += v > limit;
      }
    }
  }
  const auto r = swarm.run().record();
  st.completed = r.completed;
  st.steps = r.steps;
  return st;
}

class SonsRwRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    stats_ = fly_rw(1);
    const auto& s = stats_;
    std::cout << "[ SoNS-RW  ] seed 1: completed " << s.completed << " after " << s.steps << " recorded steps; align "
              << s.align_steps << " steps, prepare " << s.prepare_steps << " steps, all payloads off "
              << s.all_off_steps << " steps\n"
              << "[ SoNS-RW  ] fastest sampling UAV " << s.fastest_sampling << " m/s (while aligning "
              << s.fastest_aligning << "); UAV-steps over 1.01 m/s with payload on: end of step "
              << s.fast_sampling_end << ", start of step " << s.fast_sampling_start << ", aligning "
              << s.fast_while_aligning << "\n"
              << "[ SoNS-RW  ] visits counted with every payload off " << s.visits_while_all_off
              << ", while the brain prepares " << s.visits_while_preparing << " (UAV-steps sampling then "
              << s.sampling_while_preparing << ")\n";
  }
  static RwRunStats stats_;
};
RwRunStats SonsRwRun::stats_;

TEST_F(SonsRwRun, CompletesAndTurnsAtTheBoundaries) {
  EXPECT_TRUE(stats_.completed);
  EXPECT_GT(stats_.align_steps, 0);
  EXPECT_GT(stats_.prepare_steps, 0);
}

TEST_F(SonsRwRun, NoSamplingUavFasterThanOnePointZeroOneMetresPerSecondWithPayloadOn) {
  EXPECT_EQ(stats_.fast_sampling_end, 0) << "fastest " << stats_.fastest_sampling << " m/s";
}

TEST_F(SonsRwRun, NoSamplingUavFasterThanOnePointZeroOneMetresPerSecondWhileTheBrainAligns) {
  EXPECT_GT(stats_.align_steps, 0);
  EXPECT_EQ(stats_.fast_while_aligning, 0) << "fastest " << stats_.fastest_aligning << " m/s";
}

TEST_F(SonsRwRun, NoVisitCountedWhileEveryPayloadIsOff) {
  EXPECT_GT(stats_.all_off_steps, 0);
  EXPECT_EQ(stats_.visits_while_all_off, 0);
}

TEST_F(SonsRwRun, NoVisitCountedWhileTheBrainPrepares) {
  EXPECT_EQ(stats_.visits_while_preparing, 0);
}

}  // namespace
}  // namespace swarmsweep
