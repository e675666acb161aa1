// Whole-swarm SoNS checks in one process (SPEC section 6 "SoNS", "SoNS-BS", "SoNS-RW"), on the
// Swarm of sons_swarm.hpp. Lives with the DDS tests only because this executable links the sim backend.
#include "inprocess_runner.hpp"
#include "sons_swarm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

namespace swarmsweep {
namespace {

// ---------------------------------------------------------------- the formed start's hierarchy

class FormedStart : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    swarm_ = new Swarm(sons_scenario("sons-bs"));
    settle_steps_ = run_until_go(*swarm_, 600);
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
  std::string list;
  for (const auto& p : hierarchy_problems(*swarm_)) list += "\n  " + p;
  EXPECT_TRUE(list.empty()) << list;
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
