// sons-arw's rules (agent/controllers/adaptive_walk.hpp), each on its own, on the scripted HAL and
// on an ideal rigid line flown through a square arena.
#include "controllers/fake_robot.hpp"
#include "controllers/sons_heartbeat.hpp"
#include "swarmsweep/controllers/adaptive_walk.hpp"
#include "swarmsweep/controllers/formation.hpp"
#include "swarmsweep/controllers/sons_message.hpp"
#include "swarmsweep/hal/geometry.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>

namespace swarmsweep {
namespace {

using controllers::AdaptiveWalkSweep;
using controllers::BrainMotion;
using controllers::CaterpillarParams;
using controllers::EdgeMemory;
using controllers::Formation;
using controllers::SonsArwParams;
using controllers::SonsController;
using controllers::SonsMessage;
using controllers::SonsParams;
using controllers::SweptMemory;
using hal::deg2rad;
using hal::heading_vector;
using hal::rotate;
using testing::FakeRobot;

const Formation kLine = Formation::caterpillar(CaterpillarParams{});

// A square arena of side 40 m centred on (0, 0), as half-planes in the world frame.
struct Edge {
  Eigen::Vector2d normal;
  double offset;
  double distance(const Eigen::Vector2d& p) const { return normal.dot(p) + offset; }
};
const std::vector<Edge> kSquare{{{0, 1}, 20}, {{-1, 0}, 20}, {{0, -1}, 20}, {{1, 0}, 20}};

// A convex polygon's edges (vertices counter-clockwise) as half-planes.
std::vector<Edge> edges_of(const std::vector<Eigen::Vector2d>& v) {
  std::vector<Edge> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector2d d = (v[(i + 1) % v.size()] - v[i]).normalized();
    const Eigen::Vector2d n(-d.y(), d.x());
    out.push_back({n, -n.dot(v[i])});
  }
  return out;
}

// The brain of an ideal rigid line: every node exactly at its place, every command flown exactly,
// and each edge reported (in the brain's frame) while any node is within its camera's reach of it.
class RigidLine {
 public:
  RigidLine(const SonsArwParams& p, std::uint64_t seed, Eigen::Vector2d brain, double yaw_deg,
            std::vector<Edge> arena_edges = kSquare)
      : robot(seed), walk(p, 1.0, kLine), position(brain), arena(std::move(arena_edges)) {
    robot.flight_state.yaw = deg2rad(yaw_deg);
    robot.flight_state.altitude = 4;
  }
  Eigen::Vector2d node(int n) const { return position + rotate(kLine.offset_from(0, n), robot.flight_state.yaw); }
  double clearance() const {
    double c = 1e9;
    for (int n = 0; n < kLine.size(); ++n) {
      for (const auto& e : arena) c = std::min(c, e.distance(node(n)));
    }
    return c;
  }
  BrainMotion step() {
    const double yaw = robot.flight_state.yaw;
    reported.clear();
    robot.edges.clear();
    for (const auto& e : arena) {
      const hal::BoundaryDetection seen{e.distance(position), rotate(e.normal, -yaw)};
      if (std::abs(seen.distance) <= 4) robot.edges.push_back(seen);  // the brain's own camera, 4 m up
      for (int n = 0; n < kLine.size(); ++n) {
        if (std::abs(e.distance(node(n))) > 1.5) continue;
        reported.push_back(seen);
        break;
      }
    }
    walk.hear(reported);
    const BrainMotion m = walk.step(robot);
    robot.flight_state.yaw = yaw + m.yaw_rate * robot.period;
    position += rotate(m.velocity, robot.flight_state.yaw) * robot.period;
    robot.flight_state.body_velocity = {m.velocity.x(), m.velocity.y(), 0};
    ++robot.step_index;
    return m;
  }
  // The fastest node's speed under motion m.
  static double fastest(const BrainMotion& m) {
    double v = 0;
    for (int n = 0; n < kLine.size(); ++n) {
      const Eigen::Vector2d o = kLine.offset_from(0, n);
      v = std::max(v, (m.velocity + m.yaw_rate * Eigen::Vector2d(-o.y(), o.x())).norm());
    }
    return v;
  }

  FakeRobot robot;
  AdaptiveWalkSweep walk;
  Eigen::Vector2d position;
  std::vector<Edge> arena;
  std::vector<hal::BoundaryDetection> reported;
};

// ---------------------------------------------------------------- memories

TEST(EdgeMemory, OneEdgeSeenTwiceIsOneEdgeAndTheNewestSightingWins) {
  EdgeMemory m(10, 1.5);
  EXPECT_EQ(m.observe({0, 0}, 3.0, {0, 1}), 0u);
  EXPECT_EQ(m.observe({0, 1}, 4.1, {0, 1}), 0u);  // the same line, 10 cm off: replaced
  ASSERT_EQ(m.edges().size(), 1u);
  EXPECT_NEAR(m.edges()[0].distance({0, 0}), 3.1, 1e-12);
  EXPECT_EQ(m.observe({0, 0}, 3.0, {1, 0}), 1u);   // another normal
  EXPECT_EQ(m.observe({0, 0}, -5.0, {0, 1}), 2u);  // the same normal, 8 m away: another edge
  EXPECT_NEAR(m.clearance({0, 0}), -5.0, 1e-12);
}

TEST(SweptMemory, FreshUntilSweptThenFreshAgainOverTheHorizon) {
  SweptMemory m(1.0, 100);
  EXPECT_DOUBLE_EQ(m.freshness({2.5, -3.5}, 0), 1);
  m.mark({2.5, -3.5}, 10);
  EXPECT_DOUBLE_EQ(m.freshness({2.1, -3.9}, 10), 0);  // the same cell
  EXPECT_DOUBLE_EQ(m.freshness({2.5, -3.5}, 60), 0.5);
  EXPECT_DOUBLE_EQ(m.freshness({2.5, -3.5}, 500), 1);
  EXPECT_DOUBLE_EQ(m.freshness({3.5, -3.5}, 10), 1);  // the next cell
}

TEST(SonsMessageEdges, RoundTripToACentimetreAndTheAssignmentsMakeRoom) {
  SonsMessage m;
  m.flags = SonsMessage::Go | SonsMessage::Settled;
  m.edges = {{1.234, heading_vector(deg2rad(-100))}, {-0.5, heading_vector(deg2rad(30))}};
  for (int i = 0; i < 7; ++i) m.assignments.emplace_back(static_cast<std::int16_t>(10 + i), static_cast<std::int8_t>(i));
  const auto bytes = m.encode();
  EXPECT_LE(bytes.size(), SonsMessage::kMaxBytes);
  const auto d = SonsMessage::decode(bytes);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->flags, m.flags);  // the edge count is not a flag
  ASSERT_EQ(d->edges.size(), 2u);
  EXPECT_NEAR(d->edges[0].distance, 1.23, 1e-9);
  EXPECT_NEAR(d->edges[0].inward_normal.x(), m.edges[0].inward_normal.x(), 1e-4);
  EXPECT_NEAR(d->edges[0].inward_normal.y(), m.edges[0].inward_normal.y(), 1e-4);
  EXPECT_NEAR(d->edges[1].distance, -0.5, 1e-9);
  EXPECT_EQ(d->assignments.size(), SonsMessage::max_assignments(2));
  EXPECT_EQ(SonsMessage::max_assignments(2), 5u);
  EXPECT_EQ(SonsMessage::max_assignments(0), SonsMessage::kMaxAssignments);
}

TEST(SonsMessageEdges, WithoutEdgesTheBytesAreThePapersMethods) {
  SonsMessage m;
  m.flags = SonsMessage::Go;
  m.assignments.emplace_back(3, 4);
  const auto bytes = m.encode();
  EXPECT_EQ(bytes.size(), SonsMessage::kFixedBytes + SonsMessage::kAssignmentBytes);
  EXPECT_EQ(bytes[22], SonsMessage::Go);
}

// ---------------------------------------------------------------- the turn at an edge

TEST(SonsArwTurn, AboutTheBrainTheLineAlongAnEdgeWouldSwingOutAboutItsEndItStaysIn) {
  AdaptiveWalkSweep walk(SonsArwParams{}, 1.0, kLine);
  // The line along a northern edge 0.5 m ahead: brain facing north, the line across x.
  walk.edges().observe({0, 0}, 0.5, {0, -1});
  const AdaptiveWalkSweep::Pose at_edge{{0, 0}, M_PI / 2};
  const Eigen::Vector2d left = kLine.offset_from(0, 0) + Eigen::Vector2d(0, 9.5);  // the west end
  const Eigen::Vector2d right(0, -9.5);
  EXPECT_FALSE(walk.keeps_inside(at_edge, Eigen::Vector2d::Zero(), deg2rad(90)));
  EXPECT_FALSE(walk.keeps_inside(at_edge, Eigen::Vector2d::Zero(), deg2rad(-90)));
  // About the west end, the east end swings south (clockwise): inside. Counter-clockwise: out.
  EXPECT_TRUE(walk.keeps_inside(at_edge, left, deg2rad(-90)));
  EXPECT_FALSE(walk.keeps_inside(at_edge, left, deg2rad(90)));
  EXPECT_TRUE(walk.keeps_inside(at_edge, right, deg2rad(90)));
  EXPECT_FALSE(walk.keeps_inside(at_edge, right, deg2rad(-90)));
}

TEST(SonsArwTurn, EveryPlannedTurnAtAnEdgeKeepsEveryNodeInsideAllTheWay) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    AdaptiveWalkSweep walk(SonsArwParams{}, 1.0, kLine);
    hal::Random rng(seed);
    // A corner: the line's west end 0.6 m from a western edge, the line 0.6 m from a northern one.
    walk.edges().observe({0, 0}, 0.6, {0, -1});
    walk.edges().observe({0, 0}, 10.1, {1, 0});
    const AdaptiveWalkSweep::Pose from{{0, 0}, M_PI / 2};
    const auto turn = walk.plan(from, {0, 1}, 0, 0, rng);
    ASSERT_TRUE(turn) << "seed " << seed;
    for (int i = 0; i <= 100; ++i) {
      const double a = turn->rotation * i / 100;
      const AdaptiveWalkSweep::Pose at{from.position + rotate(turn->pivot, from.yaw) - rotate(turn->pivot, from.yaw + a),
                                       from.yaw + a};
      for (int n = 0; n < kLine.size(); ++n) {
        const Eigen::Vector2d p = walk.node_position(at, n);
        EXPECT_GE(walk.edges().clearance(p), 0.5 - 1e-6) << "seed " << seed << " node " << n << " at " << i << " %";
      }
    }
  }
}

TEST(SonsArwTurn, AWalkOfFiveMinutesNeverTakesANodeOutOfTheArena) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    RigidLine line(SonsArwParams{}, seed, {10, -19.5}, 90);
    double worst = 1e9;
    int turns = 0;
    for (int k = 0; k < 3000; ++k) {
      const auto before = line.walk.phase();
      line.step();
      turns += before == AdaptiveWalkSweep::Phase::Leg && line.walk.phase() != AdaptiveWalkSweep::Phase::Leg;
      worst = std::min(worst, line.clearance());
    }
    EXPECT_GT(turns, 5) << "seed " << seed;
    EXPECT_GE(worst, 0.0) << "seed " << seed;  // no node ever beyond an edge's line
  }
}

// Arenas where a rigid 20 m line that keeps its shape used to fail (issue 32): a 30-degree corner, a
// 4:1 rectangle, and a polygon with two adjacent edges 5 degrees apart. With the corner sweeps and
// crab legs the line's nodes reach into every corner, and no node ever crosses an edge.
struct ArenaCase {
  const char* name;
  std::vector<Eigen::Vector2d> vertices;
  Eigen::Vector2d brain;  // the line along edge 0, facing north, every node inside
};
const std::vector<ArenaCase> kArenas = {
    {"triangle with a 30-degree corner", {{-20.71, -38.64}, {20.71, -38.64}, {0, 38.64}}, {0, -38.0}},
    {"4:1 rectangle", {{-40, -10}, {40, -10}, {40, 10}, {-40, 10}}, {0, -9.5}},
    {"polygon with edges 5 degrees apart", {{-30, -20}, {30, -20}, {36, 0}, {37, 5}, {10, 25}, {-30, 15}}, {0, -19.5}},
};

TEST(SonsArwArenas, EveryNodeStaysInsideAndTheLineReachesIntoEveryCorner) {
  for (const auto& arena : kArenas) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(::testing::Message() << arena.name << ", seed " << seed);
      RigidLine line(SonsArwParams{}, seed, arena.brain, 90, edges_of(arena.vertices));
      ASSERT_GE(line.clearance(), 0.0);
      double worst = 1e9;
      std::vector<double> nearest(arena.vertices.size(), 1e9);  // each corner's nearest node so far
      for (int k = 0; k < 12000; ++k) {  // 20 minutes
        line.step();
        worst = std::min(worst, line.clearance());
        for (std::size_t v = 0; v < arena.vertices.size(); ++v) {
          for (int n = 0; n < kLine.size(); ++n) {
            if (kLine.node(n).role != controllers::NodeRole::Sampling) continue;
            nearest[v] = std::min(nearest[v], (line.node(n) - arena.vertices[v]).norm());
          }
        }
      }
      EXPECT_GE(worst, 0.0);
      // The nearest a node may come to a corner of angle a, inside_margin_m from both edges, is
      // margin / sin(a / 2): 0.77 m at 30 degrees. Within 2 m, a node sweeps the corner's cells.
      for (std::size_t v = 0; v < arena.vertices.size(); ++v) EXPECT_LT(nearest[v], 2.0) << "corner " << v;
    }
  }
}

// fresh_targets: once less ground never swept is left than a line's width, the line is aimed at what
// is left, a corner's tip first: a sampling node comes within corner_margin_m of both its edges
// (0.19 m from a 30-degree tip), where inside_margin_m alone stops it at 0.77 m.
TEST(SonsArwArenas, AimedLegsTakeASamplingNodeIntoEveryCornersTip) {
  for (const bool aimed : {true, false}) {
    SonsArwParams p;
    p.fresh_targets = aimed;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(::testing::Message() << (aimed ? "aimed" : "not aimed") << ", seed " << seed);
      const auto& arena = kArenas[0];
      RigidLine line(p, seed, arena.brain, 90, edges_of(arena.vertices));
      std::vector<double> nearest(arena.vertices.size(), 1e9);
      double worst = 1e9;
      for (int k = 0; k < 12000; ++k) {
        line.step();
        worst = std::min(worst, line.clearance());
        for (std::size_t v = 0; v < arena.vertices.size(); ++v) {
          for (int n = 0; n < kLine.size(); ++n) {
            if (kLine.node(n).role == controllers::NodeRole::Sampling) nearest[v] = std::min(nearest[v], (line.node(n) - arena.vertices[v]).norm());
          }
        }
      }
      EXPECT_GE(worst, 0.0);
      const double tip = *std::max_element(nearest.begin(), nearest.end());  // the corner reached least deep
      if (aimed) {
        EXPECT_LT(tip, 0.35);
      } else {
        EXPECT_GT(tip, 0.7);
      }
    }
  }
}

TEST(SonsArwArenas, TheCornerTipsAreWhereBothEdgesAreTheCornerMarginAway) {
  AdaptiveWalkSweep walk(SonsArwParams{}, 1.0, kLine);
  walk.edges().observe({0, 0}, 5, {0, 1});   // y >= -5
  walk.edges().observe({0, 0}, 5, {-1, 0});  // x <= 5
  walk.edges().observe({0, 0}, 5, {1, 0});   // x >= -5
  const auto tips = walk.corner_tips();
  ASSERT_EQ(tips.size(), 2u);  // the two corners of the edges met; the parallel pair meets nowhere
  for (const auto& t : tips) {
    EXPECT_NEAR(t.y(), -5 + 0.05, 1e-9);
    EXPECT_NEAR(std::abs(t.x()), 5 - 0.05, 1e-9);
  }
}

TEST(SonsArwArenas, AdjacentEdgesFiveDegreesApartAreRememberedAsTwo) {
  RigidLine line(SonsArwParams{}, 1, kArenas[2].brain, 90, edges_of(kArenas[2].vertices));
  for (int k = 0; k < 12000; ++k) line.step();
  EXPECT_EQ(line.walk.edges().edges().size(), 6u);
}

// ---------------------------------------------------------------- the heading choice

TEST(SonsArwHeading, NeverWithinTheExcludedSectorNorIntoTheEdgeItStandsAt) {
  SonsArwParams p;
  p.edge_strips = false;
  const double exclusion = deg2rad(p.reverse_exclusion_deg);
  for (const bool fresh : {true, false}) {
    p.fresh_heading = fresh;
    for (std::uint64_t seed = 1; seed <= 200; ++seed) {
      AdaptiveWalkSweep walk(p, 1.0, kLine);
      hal::Random rng(seed);
      // Flying north-east at 30 degrees to a northern edge; the east end has reached it.
      const double yaw = deg2rad(60);
      const AdaptiveWalkSweep::Pose from{{0, 0}, yaw};
      const Eigen::Vector2d east_end = walk.node_position(from, 0) + rotate(Eigen::Vector2d(0, -9.5), yaw);
      walk.edges().observe({0, 0}, 0.5 + east_end.y(), {0, -1});
      const Eigen::Vector2d travel = heading_vector(yaw);
      const auto turn = walk.plan(from, travel, 0, 0, rng);
      ASSERT_TRUE(turn) << "seed " << seed;
      const Eigen::Vector2d d = heading_vector(turn->heading);
      EXPECT_GT(std::acos(std::clamp(d.dot(-travel), -1.0, 1.0)), exclusion - 1e-9) << "seed " << seed;
      EXPECT_GE(d.dot(Eigen::Vector2d(0, -1)), -1e-9) << "seed " << seed;  // away from the edge
    }
  }
}

TEST(SonsArwHeading, AtAnEdgeNotYetSweptTheLegRunsAlongItWithAnEndAtTheEdge) {
  AdaptiveWalkSweep walk(SonsArwParams{}, 1.0, kLine);
  hal::Random rng(3);
  walk.edges().observe({0, 0}, 0.5, {0, -1});  // the line along a northern edge
  const AdaptiveWalkSweep::Pose from{{0, 0}, M_PI / 2};
  const auto turn = walk.plan(from, {0, 1}, 0, 0, rng);
  ASSERT_TRUE(turn);
  EXPECT_TRUE(turn->strip);
  EXPECT_NEAR(std::abs(std::cos(turn->heading)), 1, 1e-9);  // east or west, along the edge
  EXPECT_NEAR(turn->pivot.norm(), 9.5, 1e-9);               // about an end
  EXPECT_TRUE(walk.edges().edges()[0].stripped);
  // Once swept along, the same edge gets a random heading instead.
  const auto again = walk.plan(from, {0, 1}, 0, 0, rng);
  ASSERT_TRUE(again);
  EXPECT_FALSE(again->strip);
}

TEST(SonsArwHeading, PrefersGroundNotSweptRecently) {
  SonsArwParams p;
  p.edge_strips = false;
  p.heading_candidates = 64;
  int east = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    AdaptiveWalkSweep walk(p, 1.0, kLine);
    hal::Random rng(seed);
    walk.edges().observe({0, 0}, 0.5, {0, -1});
    for (double x = -60; x < 0; x += 0.5) {
      for (double y = -60; y < 1; y += 0.5) walk.swept().mark({x, y}, 0);  // the west has just been swept
    }
    const auto turn = walk.plan({{0, 0}, M_PI / 2}, {0, 1}, 0, 1, rng);
    ASSERT_TRUE(turn);
    east += std::cos(turn->heading) > 0;
  }
  EXPECT_EQ(east, 20);
}

// ---------------------------------------------------------------- the sampling pause

TEST(SonsArwPause, PausedOnlyWhileATurnMovesSomeNodeFasterThanTheSamplingSpeed) {
  for (const double tip : {3.0, 1.0}) {
    SonsArwParams p;
    p.turn_tip_speed_m_s = tip;
    RigidLine line(p, 7, {10, -19.5}, 90);
    int paused = 0, fast = 0;
    bool lead = false;
    for (int k = 0; k < 3000; ++k) {
      const BrainMotion m = line.step();
      const double v = RigidLine::fastest(m);
      if (!m.sampling_paused) {
        EXPECT_LE(v, 1.0 + 1e-9) << "tip " << tip << " step " << k;  // sampling: at most the sampling speed
        lead = false;
        continue;
      }
      ++paused;
      // Paused: the hold-still lead (which lets the pause reach the whole tree), then a fast turn.
      if (v == 0) {
        lead = true;
      } else {
        EXPECT_GT(v, 1.0) << "tip " << tip << " step " << k;
        fast += lead;
      }
    }
    if (tip > 1) {
      EXPECT_GT(fast, 0);
    } else {
      EXPECT_EQ(paused, 0);  // turns slow enough to sample never pause
    }
  }
}

// A sampling node told Paused keeps sampling while its own speed meets the sampling rule, with
// sample_while_paused_if_slow (sons-arw); without it (the paper's methods) it stops.
class FakeUav : public FakeRobot {
 public:
  explicit FakeUav(int id) : FakeRobot(9), id_(id) {}
  int id() const override { return id_; }

 private:
  int id_;
};

class PausedSamplingNode : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    SonsParams p;
    p.sample_while_paused_if_slow = GetParam();
    controller = std::make_unique<SonsController>(p, std::make_unique<AdaptiveWalkSweep>(SonsArwParams{}, 1.0, kLine));
    controller->init(uav);
    step(SonsMessage::Recruiting, false);
    step(SonsMessage::Recruiting, true);
    ASSERT_EQ(controller->node().node(), 5);
  }
  void step(std::uint8_t flags, bool assign, double speed = 0) {
    SonsMessage m = testing::brain_heartbeat(flags);
    if (assign) m.assignments.emplace_back(5, 5);
    uav.inbox = {{0, m.encode(), std::nullopt}};
    uav.neighbour_list = {{0, {0, 1.5, 2.5}, 0}};
    uav.flight_state.altitude = 1.5;
    uav.flight_state.body_velocity = {speed, 0, 0};
    controller->step();
    ++uav.step_index;
  }
  FakeUav uav{5};
  std::unique_ptr<SonsController> controller;
};

TEST_P(PausedSamplingNode, SamplesWhilePausedOnlyIfSlowAndAllowed) {
  step(SonsMessage::Go | SonsMessage::Paused, true, 0.5);
  EXPECT_EQ(uav.sampling, GetParam());
  step(SonsMessage::Go | SonsMessage::Paused, true, 2.0);
  EXPECT_FALSE(uav.sampling);  // too fast for the sampling rule either way
  step(SonsMessage::Go, true, 0.5);
  EXPECT_TRUE(uav.sampling);
}

INSTANTIATE_TEST_SUITE_P(Both, PausedSamplingNode, ::testing::Bool());

}  // namespace
}  // namespace swarmsweep
