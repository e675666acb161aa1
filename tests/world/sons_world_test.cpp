// The SoNS methods in the world model (SPEC section 6 "SoNS", "SoNS-BS", "SoNS-RW"): the formed
// starts, and what a rigid caterpillar sweeping the southern strip counts. The whole swarm with
// its controllers is in tests/dds/sons_swarm_test.cpp (it needs the sim backend).
#include "world/test_util.hpp"
#include "swarmsweep/controllers/formation.hpp"
#include "swarmsweep/world/coverage_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace swarmsweep::world {
namespace {

using controllers::CaterpillarParams;
using controllers::Formation;
using controllers::NodeRole;

config::Scenario sons(const std::string& approach, std::uint64_t seed = 1) {
  config::Scenario s;
  s.approach = approach;
  s.seed = seed;
  return s;
}

const Formation& caterpillar() {
  static const Formation f = Formation::caterpillar(CaterpillarParams{});
  return f;
}

TEST(SonsFormedStart, BsBrainAtTenMinusNineteenPointFiveFacingNorth) {
  const auto start = start_poses(sons("sons-bs"));
  ASSERT_EQ(start.size(), 25u);
  EXPECT_NEAR(start[0].position.x(), 10, 1e-12);
  EXPECT_NEAR(start[0].position.y(), -19.5, 1e-12);
  EXPECT_NEAR(start[0].position.z(), 4, 1e-12);
  for (const auto& u : start) EXPECT_NEAR(u.yaw, M_PI / 2, 1e-12);
}

TEST(SonsFormedStart, BsLineAlongTheSouthernBoundaryCoveringXFromZeroToTwenty) {
  const auto start = start_poses(sons("sons-bs"));
  std::vector<double> xs;
  for (int i = 0; i < 25; ++i) {
    const auto& u = start[static_cast<std::size_t>(i)];
    const bool sampling = caterpillar().node(i).role == NodeRole::Sampling;
    EXPECT_NEAR(u.position.y(), -19.5, 1e-9) << "agent " << i;  // one line across the direction of travel
    EXPECT_NEAR(u.position.z(), sampling ? 1.5 : 4.0, 1e-12) << "agent " << i;
    EXPECT_EQ(u.velocity, Eigen::Vector3d::Zero());
    if (sampling) xs.push_back(u.position.x());
  }
  std::sort(xs.begin(), xs.end());
  ASSERT_EQ(xs.size(), 20u);
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(xs[static_cast<std::size_t>(k)], 0.5 + k, 1e-9);  // above the cell centres
}

TEST(SonsFormedStart, AgentIHoldsNodeIsPose) {
  const auto start = start_poses(sons("sons-bs"));
  const Eigen::Vector2d brain = start[0].position.head<2>();
  for (int i = 0; i < 25; ++i) {
    const Eigen::Vector2d expected = brain + hal::rotate(caterpillar().offset_from(0, i), start[0].yaw);
    EXPECT_NEAR((start[static_cast<std::size_t>(i)].position.head<2>() - expected).norm(), 0, 1e-12) << "agent " << i;
  }
}

TEST(SonsFormedStart, RwBrainAtTheSouthEastCornerFacingARandomInwardHeading) {
  std::vector<double> headings;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto start = start_poses(sons("sons-rw", seed));
    ASSERT_EQ(start.size(), 25u);
    EXPECT_NEAR(start[0].position.x(), 20, 1e-12);
    EXPECT_NEAR(start[0].position.y(), -20, 1e-12);
    EXPECT_NEAR(start[0].position.z(), 4, 1e-12);
    const double yaw_deg = hal::rad2deg(start[0].yaw);
    EXPECT_GE(yaw_deg, 90);
    EXPECT_LE(yaw_deg, 180);
    for (const auto& u : start) EXPECT_NEAR(u.yaw, start[0].yaw, 1e-12);
    headings.push_back(yaw_deg);
  }
  std::sort(headings.begin(), headings.end());
  EXPECT_GT(headings.back() - headings.front(), 20);  // the heading is drawn, not fixed
}

TEST(SonsFormedStart, ScatteredStartUsesTheDecentralisedArea) {
  auto s = sons("sons-bs");
  s.world.sons_start.formed = false;
  const auto start = start_poses(s);
  ASSERT_EQ(start.size(), 25u);
  for (const auto& u : start) {
    EXPECT_GE(u.position.x(), -10);
    EXPECT_LE(u.position.x(), 10);
    EXPECT_GE(u.position.y(), -20);
    EXPECT_LE(u.position.y(), -17);
    EXPECT_NEAR(u.position.z(), 1.5, 1e-12);
  }
}

// The ground truth of an ideal SoNS-BS strip: every UAV of the formed start flies north at 1 m/s
// in its place, sampling UAVs with their payload on. The 20 sampling columns x in [0, 20] are
// visited exactly once each, the other half of the arena not at all.
TEST(SonsWorld, RigidCaterpillarSweepingTheSouthernStripVisitsItsCellsExactlyOnce) {
  const auto s = sons("sons-bs");
  World w(config::resolved_world(s), s.period_s(), start_poses(s), s.seed);
  std::vector<protocol::Command> commands(25);
  std::vector<const protocol::Command*> pointers;
  for (int i = 0; i < 25; ++i) {
    const bool sampling = caterpillar().node(i).role == NodeRole::Sampling;
    commands[static_cast<std::size_t>(i)] = test::command(1.0, sampling ? 1.5 : 4.0, sampling);
    pointers.push_back(&commands[static_cast<std::size_t>(i)]);
  }
  // 39 m at 1 m/s after 0.5 s of acceleration: y = 19.5 after 39.25 s.
  for (int k = 0; k < 393; ++k) w.advance(pointers);
  ASSERT_GT(w.uavs()[5].position.y(), 19.0);
  const auto& g = w.coverage();
  for (int iy = 0; iy < g.ny(); ++iy) {
    for (int ix = 0; ix < g.nx(); ++ix) {
      const auto c = g.cell_centre({ix, iy});
      EXPECT_EQ(g.visits({ix, iy}), c.x() > 0 ? 1 : 0) << "cell (" << c.x() << ", " << c.y() << ")";
    }
  }
  EXPECT_DOUBLE_EQ(g.covered_fraction(), 0.5);
}

// Sampling paused (SoNS-RW's Preparation phase): the formation turning with every payload off
// counts no visit, however fast it turns.
TEST(SonsWorld, NoVisitWhileEveryPayloadIsOff) {
  const auto s = sons("sons-rw");
  World w(config::resolved_world(s), s.period_s(), start_poses(s), s.seed);
  std::vector<protocol::Command> commands(25);
  std::vector<const protocol::Command*> pointers;
  const Formation& f = caterpillar();
  const double rate = 3.0 / 9.5;  // prepare_rate: the farthest sampling UAV at 3 m/s
  for (int i = 0; i < 25; ++i) {
    const Eigen::Vector2d r = f.offset_from(0, i);
    auto& c = commands[static_cast<std::size_t>(i)];
    c = test::command(0, f.node(i).altitude, false, rate);
    c.body_vx = -rate * r.y();  // rotation about the brain
    c.body_vy = rate * r.x();
    pointers.push_back(&c);
  }
  for (int k = 0; k < 50; ++k) w.advance(pointers);
  EXPECT_EQ(w.coverage().covered_cells(), 0u);
  double fastest = 0;
  for (const auto& u : w.uavs()) fastest = std::max(fastest, u.velocity.head<2>().norm());
  EXPECT_GT(fastest, 2.0);  // the speed limit was indeed lifted
}

}  // namespace
}  // namespace swarmsweep::world
