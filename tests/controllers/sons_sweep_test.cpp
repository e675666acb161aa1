// The SoNS brains' sweep behaviours (SPEC section 6 "SoNS-BS", "SoNS-RW"), each rule on its own,
// on the scripted HAL.
#include "controllers/fake_robot.hpp"
#include "controllers/sons_heartbeat.hpp"
#include "swarmsweep/controllers/formation.hpp"
#include "swarmsweep/controllers/sons_message.hpp"
#include "swarmsweep/controllers/sons_sweep.hpp"
#include "swarmsweep/hal/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

namespace swarmsweep {
namespace {

using controllers::BoustrophedonSweep;
using controllers::BrainMotion;
using controllers::CaterpillarParams;
using controllers::Formation;
using controllers::RandomWalkSweep;
using controllers::SonsBsParams;
using controllers::SonsController;
using controllers::SonsMessage;
using controllers::SonsParams;
using controllers::SonsRwParams;
using hal::deg2rad;
using hal::rad2deg;
using hal::wrap_angle;
using testing::FakeRobot;

using RwPhase = RandomWalkSweep::Phase;
using BsPhase = BoustrophedonSweep::Phase;

// The default formation's numbers, as the controller factory passes them.
const double kRadius = Formation::caterpillar(CaterpillarParams{}).max_radius();          // 9.5 m
const double kShift = Formation::caterpillar(CaterpillarParams{}).sampling_width();        // 20 m

RandomWalkSweep default_rw() { return RandomWalkSweep(SonsRwParams{}, 1.0, kRadius); }

// A boundary `distance` m away whose inward normal, in the body frame, points at `normal_deg`.
hal::BoundaryDetection edge(double distance, double normal_deg) {
  return {distance, hal::heading_vector(deg2rad(normal_deg))};
}

// A FakeRobot with another id (a non-brain node).
class FakeUav : public FakeRobot {
 public:
  explicit FakeUav(int id, std::uint64_t seed = 1) : FakeRobot(seed), id_(id) {}
  int id() const override { return id_; }

 private:
  int id_;
};

// A straight edge fixed in the world (inward normal at `normal_world_deg`, world frame), which the
// FakeRobot's camera reports in its body frame as the robot yaws in place.
void show_world_edge(FakeRobot& robot, double distance, double normal_world_deg) {
  robot.edges = {{distance, hal::heading_vector(deg2rad(normal_world_deg) - robot.flight_state.yaw)}};
}

// ---------------------------------------------------------------- SoNS-BS

TEST(SonsBs, SweepsForwardAtOneMetrePerSecond) {
  FakeRobot robot;
  BoustrophedonSweep bs(SonsBsParams{}, 1.0, kShift);
  const BrainMotion m = bs.step(robot);
  EXPECT_EQ(m.velocity, Eigen::Vector2d(1, 0));
  EXPECT_DOUBLE_EQ(m.yaw_rate, 0);
  EXPECT_FALSE(m.sampling_paused);
  EXPECT_EQ(bs.phase(), BsPhase::Sweep);
}

TEST(SonsBs, KeepsSweepingUntilFiftyCentimetresBeyondTheBoundary) {
  FakeRobot robot;
  BoustrophedonSweep bs(SonsBsParams{}, 1.0, kShift);
  robot.edges = {edge(-0.49, 180)};  // the northern edge, behind us: we are flying out of it
  EXPECT_EQ(bs.step(robot).velocity, Eigen::Vector2d(1, 0));
  EXPECT_EQ(bs.phase(), BsPhase::Sweep);
  robot.edges = {edge(-0.51, 180)};
  EXPECT_EQ(bs.step(robot).velocity, Eigen::Vector2d(0, 1));  // shift to the left
  EXPECT_EQ(bs.phase(), BsPhase::Shift);
}

TEST(SonsBs, IgnoresACrossedEdgeItIsFlyingInto) {
  FakeRobot robot;
  BoustrophedonSweep bs(SonsBsParams{}, 1.0, kShift);
  robot.edges = {edge(-2, 0)};  // outside, but the interior is ahead
  EXPECT_EQ(bs.step(robot).velocity, Eigen::Vector2d(1, 0));
  EXPECT_EQ(bs.phase(), BsPhase::Sweep);
}

TEST(SonsBs, ShiftsByTheFormationLengthThenSweepsBack) {
  FakeRobot robot;
  BoustrophedonSweep bs(SonsBsParams{}, 1.0, kShift);
  robot.edges = {edge(-0.6, 180)};
  double shifted = 0;
  int steps = 0;
  BrainMotion m = bs.step(robot);
  while (bs.phase() == BsPhase::Shift && steps < 1000) {
    EXPECT_EQ(m.velocity, Eigen::Vector2d(0, 1));
    shifted += m.velocity.y() * robot.period;
    ++steps;
    m = bs.step(robot);
  }
  EXPECT_EQ(steps, 200);  // 20 m at 1 m/s, 0.1 s steps
  EXPECT_NEAR(shifted, 20.0, 1e-9);
  EXPECT_EQ(bs.direction(), -1);
  EXPECT_EQ(m.velocity, Eigen::Vector2d(-1, 0));
  // Still 0.6 m beyond the old edge, but now sweeping away from it.
  EXPECT_EQ(bs.step(robot).velocity, Eigen::Vector2d(-1, 0));
  // At the far edge (interior now ahead of the body x axis) it shifts again, still to the left.
  robot.edges = {edge(-0.6, 0)};
  EXPECT_EQ(bs.step(robot).velocity, Eigen::Vector2d(0, 1));
}

// ---------------------------------------------------------------- SoNS-RW: straight and overshoot

TEST(SonsRw, GoesStraightAtOneMetrePerSecondWithSamplingOn) {
  FakeRobot robot;
  auto rw = default_rw();
  const BrainMotion m = rw.step(robot);
  EXPECT_EQ(m.velocity, Eigen::Vector2d(1, 0));
  EXPECT_DOUBLE_EQ(m.yaw_rate, 0);
  EXPECT_FALSE(m.sampling_paused);
  EXPECT_EQ(rw.phase(), RwPhase::Straight);
}

TEST(SonsRw, NoTurnNinetyCentimetresBeyondTheBoundary) {
  for (double normal : {180.0, 135.0, 225.0, 100.0}) {
    FakeRobot robot;
    auto rw = default_rw();
    robot.edges = {edge(-0.9, normal)};
    const BrainMotion m = rw.step(robot);
    EXPECT_EQ(m.velocity, Eigen::Vector2d(1, 0)) << "normal " << normal;
    EXPECT_DOUBLE_EQ(m.yaw_rate, 0);
    EXPECT_EQ(rw.phase(), RwPhase::Straight);
  }
}

TEST(SonsRw, NoTurnExactlyNinetyFiveCentimetresBeyondTheBoundary) {
  FakeRobot robot;
  auto rw = default_rw();
  robot.edges = {edge(-0.95, 180)};
  EXPECT_EQ(rw.step(robot).velocity, Eigen::Vector2d(1, 0));
  EXPECT_EQ(rw.phase(), RwPhase::Straight);
}

TEST(SonsRw, TurnsNinetySixCentimetresBeyondTheBoundary) {
  for (double normal : {180.0, 135.0, 225.0, 100.0}) {
    FakeRobot robot;
    auto rw = default_rw();
    robot.edges = {edge(-0.96, normal)};
    const BrainMotion m = rw.step(robot);
    EXPECT_NE(rw.phase(), RwPhase::Straight) << "normal " << normal;
    EXPECT_EQ(m.velocity, Eigen::Vector2d(0, 0));  // stops: rotates in place, or pauses first
    if (rw.phase() == RwPhase::Align) EXPECT_NE(m.yaw_rate, 0);
    else EXPECT_TRUE(rw.phase() == RwPhase::Pause && m.sampling_paused && m.yaw_rate == 0);
  }
}

TEST(SonsRw, IgnoresACrossedEdgeItIsFlyingInto) {
  FakeRobot robot;
  auto rw = default_rw();
  robot.edges = {edge(-3, 20)};
  EXPECT_EQ(rw.step(robot).velocity, Eigen::Vector2d(1, 0));
  EXPECT_EQ(rw.phase(), RwPhase::Straight);
}

// ---------------------------------------------------------------- SoNS-RW: the decision

// Over many seeded draws and the edge orientations met while flying out of the arena: theta_rand
// points into the arena and is never within 30 deg of the reciprocal heading.
TEST(SonsRw, ThetaRandAlwaysInwardAndNeverWithinThirtyDegreesOfReverse) {
  const auto rw = default_rw();
  hal::Random rng(7);
  double closest_to_reverse = 180;
  for (int k = 0; k < 181; ++k) {
    const double normal_deg = 90.5 + k * (179.0 / 180);  // (90, 270): the edge is behind
    const Eigen::Vector2d n = hal::heading_vector(deg2rad(normal_deg));
    for (int draw = 0; draw < 200; ++draw) {
      const auto d = rw.decide(n, rng);
      const double from_reverse = rad2deg(std::abs(wrap_angle(d.theta_rand - M_PI)));
      closest_to_reverse = std::min(closest_to_reverse, from_reverse);
      ASSERT_GE(from_reverse, 30.0) << "normal " << normal_deg << " theta_rand " << rad2deg(d.theta_rand);
      ASSERT_GT(hal::heading_vector(d.theta_rand).dot(n), 0) << "normal " << normal_deg;
    }
  }
  EXPECT_LT(closest_to_reverse, 31.0);  // the exclusion is not wider than 30 deg
}

TEST(SonsRw, ThetaRandSpreadsOverBothSidesOfTheNormal) {
  const auto rw = default_rw();
  hal::Random rng(11);
  int left = 0, right = 0;
  for (int draw = 0; draw < 2000; ++draw) {
    const double t = rw.decide(hal::heading_vector(M_PI), rng).theta_rand;
    (t > 0 ? left : right)++;
  }
  EXPECT_GT(left, 800);
  EXPECT_GT(right, 800);
}

TEST(SonsRw, DRandIsTheShortestRotationToThetaRand) {
  const auto rw = default_rw();
  hal::Random rng(3);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector2d n = hal::heading_vector(deg2rad(rng.uniform(91, 269)));
    const auto d = rw.decide(n, rng);
    ASSERT_TRUE(d.d_rand == +1 || d.d_rand == -1);
    // Turning d_rand * |theta_rand| (at most 180 deg) reaches theta_rand; the other way is longer.
    EXPECT_LE(std::abs(d.theta_rand), M_PI);
    EXPECT_EQ(d.d_rand, d.theta_rand > 0 ? +1 : -1) << "theta_rand " << rad2deg(d.theta_rand);
  }
}

struct AdjustCase {
  double normal_deg;  // inward normal, body frame
  double align_deg;   // the shortest rotation making the heading parallel to it
  int d_adjust;
};

TEST(SonsRw, DAdjustIsTheShortestRotationThatAlignsTheLineWithTheBoundary) {
  const auto rw = default_rw();
  hal::Random rng(1);
  const AdjustCase cases[] = {
      {200, 20, +1},  {160, -20, -1}, {100, -80, -1}, {260, 80, +1}, {225, 45, +1},
      {135, -45, -1}, {181, 1, +1},   {179, -1, -1},  {20, 20, +1},  {-30, -30, -1},
  };
  for (const auto& c : cases) {
    const auto d = rw.decide(hal::heading_vector(deg2rad(c.normal_deg)), rng);
    EXPECT_NEAR(rad2deg(d.align), c.align_deg, 1e-9) << "normal " << c.normal_deg;
    EXPECT_EQ(d.d_adjust, c.d_adjust) << "normal " << c.normal_deg;
    // After the rotation the heading is parallel to the normal: the line lies along the boundary.
    const Eigen::Vector2d heading = hal::heading_vector(d.align);
    const Eigen::Vector2d n = hal::heading_vector(deg2rad(c.normal_deg));
    EXPECT_NEAR(std::abs(heading.dot(n)), 1.0, 1e-12);
    EXPECT_LE(std::abs(d.align), M_PI / 2 + 1e-12);
  }
}

TEST(SonsRw, NoAdjustmentWhenTheLineIsAlreadyAlongTheBoundary) {
  const auto rw = default_rw();
  hal::Random rng(1);
  const auto d = rw.decide(hal::heading_vector(M_PI), rng);
  EXPECT_NEAR(d.align, 0, 1e-12);
  EXPECT_EQ(d.d_adjust, 0);
}

// ---------------------------------------------------------------- SoNS-RW: the rotation phases

struct Turn {
  RwPhase first = RwPhase::Straight;  // phase entered at the boundary
  RandomWalkSweep::Decision decision;
  double yaw0 = 0;
  int align_steps = 0, prepare_steps = 0;
  double max_align_rate = 0, max_prepare_rate = 0;
  bool align_paused = false;      // any Align step with sampling paused
  bool prepare_unpaused = false;  // any Prepare step with sampling on
  int pause_steps = 0;            // holding still with sampling paused before Prepare
  bool pause_unpaused = false;
  bool moved_while_pausing = false;
  bool moved_while_turning = false;
  bool wrong_align_direction = false, wrong_prepare_direction = false;
  double yaw_after_align = 0, yaw_after_prepare = 0;
  BrainMotion last;
  bool finished = false;  // straight again
};

// Flies one boundary reaction: the brain (heading yaw0) is 0.96 m beyond an edge whose inward
// normal is at `normal_world_deg` (world frame); steps until it goes straight again.
Turn fly_turn(std::uint64_t seed, double yaw0_deg, double normal_world_deg) {
  FakeRobot robot(seed);
  auto rw = default_rw();
  Turn t;
  t.yaw0 = deg2rad(yaw0_deg);
  robot.flight_state.yaw = t.yaw0;
  show_world_edge(robot, -0.96, normal_world_deg);
  hal::Random copy = robot.random();  // the draw the brain is about to make
  t.decision = rw.decide(robot.edges[0].inward_normal, copy);
  BrainMotion m = rw.step(robot);
  t.first = rw.phase();
  for (int k = 0; k < 10000 && rw.phase() != RwPhase::Straight; ++k) {
    const bool moving = m.velocity.norm() > 0;
    if (rw.phase() == RwPhase::Align) {
      ++t.align_steps;
      t.max_align_rate = std::max(t.max_align_rate, std::abs(m.yaw_rate));
      t.align_paused = t.align_paused || m.sampling_paused;
      t.wrong_align_direction = t.wrong_align_direction || m.yaw_rate * t.decision.d_adjust < 0;
      t.moved_while_turning = t.moved_while_turning || moving;
      t.yaw_after_align = robot.flight_state.yaw + m.yaw_rate * robot.period;
    } else if (rw.phase() == RwPhase::Pause) {
      ++t.pause_steps;
      t.pause_unpaused = t.pause_unpaused || !m.sampling_paused;
      t.moved_while_pausing = t.moved_while_pausing || moving || m.yaw_rate != 0;
    } else {
      ++t.prepare_steps;
      t.max_prepare_rate = std::max(t.max_prepare_rate, std::abs(m.yaw_rate));
      t.prepare_unpaused = t.prepare_unpaused || !m.sampling_paused;
      t.wrong_prepare_direction = t.wrong_prepare_direction || m.yaw_rate * t.decision.d_rand < 0;
      t.moved_while_turning = t.moved_while_turning || moving;
      t.yaw_after_prepare = robot.flight_state.yaw + m.yaw_rate * robot.period;
    }
    robot.yaw_rate_cmd = m.yaw_rate;  // the behaviour alone commands nothing: fly its motion
    robot.advance_yaw();
    show_world_edge(robot, -0.96, normal_world_deg);
    m = rw.step(robot);
  }
  t.last = m;
  t.finished = rw.phase() == RwPhase::Straight;
  return t;
}

TEST(SonsRw, AlignsOnlyWhenDRandEqualsDAdjustOtherwiseGoesStraightToThePauseBeforePrepare) {
  int aligned = 0, direct = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const double normal = 150 + static_cast<double>(seed % 61);  // 150..210 deg, edge behind
    const Turn t = fly_turn(seed, 0, normal);
    const bool same = t.decision.d_rand == t.decision.d_adjust;
    EXPECT_EQ(t.first, same ? RwPhase::Align : RwPhase::Pause)
        << "seed " << seed << " D_rand " << t.decision.d_rand << " D_adjust " << t.decision.d_adjust;
    if (same) {
      ++aligned;
      EXPECT_GT(t.align_steps, 0);
    } else {
      ++direct;
      EXPECT_EQ(t.align_steps, 0) << "seed " << seed;
    }
  }
  EXPECT_GT(aligned, 20);
  EXPECT_GT(direct, 20);
}

TEST(SonsRw, PausesSamplingAndHoldsStillForTheTreeDepthBeforeRotating) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Turn t = fly_turn(seed, 0, 150 + static_cast<double>(seed % 61));
    EXPECT_EQ(t.pause_steps, SonsRwParams{}.pause_lead_steps) << "seed " << seed;
    EXPECT_FALSE(t.pause_unpaused) << "seed " << seed;
    EXPECT_FALSE(t.moved_while_pausing) << "seed " << seed;
  }
}

TEST(SonsRw, AlignRateKeepsTheFarthestSamplingUavAtOneMetrePerSecond) {
  const auto rw = default_rw();
  EXPECT_DOUBLE_EQ(kRadius, 9.5);
  EXPECT_DOUBLE_EQ(rw.align_rate(), 1 / 9.5);
  EXPECT_LE(rw.align_rate() * 9.5, 1.0 + 1e-12);
  EXPECT_GT(rw.prepare_rate(), rw.align_rate());  // the speed limit is lifted while paused
  EXPECT_DOUBLE_EQ(rw.prepare_rate(), 3 / 9.5);
}

TEST(SonsRw, DuringAlignYawRateAtMostAlignRateAndSamplingStaysOn) {
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const double normal = 120 + static_cast<double>(seed % 121);  // 120..240 deg
    const Turn t = fly_turn(seed, 30, normal + 30);  // the same geometry, turned by 30 deg
    if (t.first != RwPhase::Align) continue;
    ++checked;
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " normal " << normal);
    EXPECT_TRUE(t.finished);
    EXPECT_LE(t.max_align_rate, 1 / 9.5 + 1e-12);
    EXPECT_LE(t.max_align_rate * 9.5, 1.0 + 1e-12);  // tip speed of the farthest sampling UAV
    EXPECT_FALSE(t.align_paused);
    EXPECT_FALSE(t.wrong_align_direction);
    EXPECT_FALSE(t.moved_while_turning);
    // Aligned: the heading is parallel to the boundary normal.
    EXPECT_NEAR(rad2deg(wrap_angle(t.yaw_after_align - t.yaw0 - t.decision.align)), 0, 0.5);
    // At 1/9.5 rad/s an alignment of a rad takes about a * 95 steps.
    EXPECT_GE(t.align_steps, static_cast<int>(std::abs(t.decision.align) * 95) - 1);
  }
  EXPECT_GT(checked, 20);
}

TEST(SonsRw, DuringPrepareSamplingIsPausedAndItTurnsToThetaRand) {
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const double normal = 120 + static_cast<double>(seed % 121);
    const Turn t = fly_turn(seed, -45, normal - 45);
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " normal " << normal);
    ASSERT_GT(t.prepare_steps, 0);
    EXPECT_TRUE(t.finished);
    ++checked;
    EXPECT_FALSE(t.prepare_unpaused);
    EXPECT_LE(t.max_prepare_rate, 3 / 9.5 + 1e-12);
    EXPECT_FALSE(t.moved_while_turning);
    EXPECT_NEAR(rad2deg(wrap_angle(t.yaw_after_prepare - t.yaw0 - t.decision.theta_rand)), 0, 0.5);
    EXPECT_FALSE(t.wrong_prepare_direction);  // the shortest way, D_rand (after an alignment: the same way on)
    // Then straight again, sampling on.
    EXPECT_EQ(t.last.velocity, Eigen::Vector2d(1, 0));
    EXPECT_FALSE(t.last.sampling_paused);
  }
  EXPECT_EQ(checked, 200);
}

// At a corner the brain can be more than 0.95 m beyond two edges at once: "toward the interior"
// then means inward past both, or the brain turns out through the other edge and has to turn
// again at once.
TEST(SonsRw, AtACornerThetaRandPointsIntoTheArenaPastBothEdges) {
  int outward = 0, runs = 0;
  std::string examples;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    FakeRobot robot(seed);
    auto rw = default_rw();
    // Heading north-west out of the north-west corner (world frame: north edge normal -y, west
    // edge normal +x), beyond the north edge by 1.2 m and the west edge by 1.0 m.
    robot.flight_state.yaw = deg2rad(135);
    const auto show = [&] {
      robot.edges = {{-1.2, hal::heading_vector(deg2rad(-90) - robot.flight_state.yaw)},
                     {-1.0, hal::heading_vector(deg2rad(0) - robot.flight_state.yaw)}};
    };
    show();
    BrainMotion m = rw.step(robot);
    ASSERT_NE(rw.phase(), RwPhase::Straight);
    for (int k = 0; k < 10000 && rw.phase() != RwPhase::Straight; ++k) {
      robot.yaw_rate_cmd = m.yaw_rate;
      robot.advance_yaw();
      show();
      m = rw.step(robot);
    }
    ASSERT_EQ(rw.phase(), RwPhase::Straight);
    ++runs;
    const Eigen::Vector2d heading = hal::heading_vector(robot.flight_state.yaw);  // world frame
    const bool inward = heading.dot(Eigen::Vector2d(0, -1)) > 0 && heading.dot(Eigen::Vector2d(1, 0)) > 0;
    if (!inward && ++outward <= 3) {
      examples += " seed " + std::to_string(seed) + ": " + std::to_string(rad2deg(robot.flight_state.yaw)) + " deg;";
    }
  }
  EXPECT_EQ(outward, 0) << "of " << runs << " draws leave through the other (west) edge, e.g." << examples;
}

// ---------------------------------------------------------------- The whole brain (SonsController)

// The brain alone on the scripted HAL, past the start timeout (so it sets off without a formation).
struct LoneBrain {
  FakeRobot robot;
  RandomWalkSweep* rw = nullptr;
  std::unique_ptr<SonsController> controller;

  explicit LoneBrain(std::uint64_t seed) : robot(seed) {
    auto behaviour = std::make_unique<RandomWalkSweep>(SonsRwParams{}, 1.0, kRadius);
    rw = behaviour.get();
    controller = std::make_unique<SonsController>(SonsParams{}, std::move(behaviour));
    robot.step_index = 600;  // 60 s: SonsParams::start_timeout_s
    controller->init(robot);
  }
  SonsMessage step() {
    robot.sent.clear();
    controller->step();
    EXPECT_EQ(robot.sent.size(), 1u);
    return *SonsMessage::decode(robot.sent.at(0).first);
  }
};

TEST(SonsRwBrain, BroadcastsPausedExactlyDuringPrepare) {
  int aligned_runs = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    LoneBrain b(seed);
    auto msg = b.step();
    ASSERT_TRUE(b.controller->node().is_brain());
    ASSERT_TRUE(b.controller->node().go());
    ASSERT_TRUE(msg.flags & SonsMessage::Go);
    EXPECT_FLOAT_EQ(msg.vx, 1.0f);
    EXPECT_DOUBLE_EQ(b.robot.altitude_cmd, 4.0);  // under way: at the supervisory altitude
    EXPECT_FALSE(msg.flags & SonsMessage::Paused);
    const double normal_world = 150 + static_cast<double>(seed % 61);
    b.robot.advance_yaw();
    bool saw_align = false, saw_prepare = false;
    for (int k = 0; k < 2000; ++k) {
      show_world_edge(b.robot, -0.96, normal_world);
      msg = b.step();
      if (b.rw->phase() == RwPhase::Align) {
        saw_align = true;
        EXPECT_FALSE(msg.flags & SonsMessage::Paused) << "seed " << seed;
        EXPECT_LE(std::abs(b.robot.yaw_rate_cmd), 1 / 9.5 + 1e-12);
        EXPECT_LE(std::abs(msg.yaw_rate), 1 / 9.5 + 1e-6);  // what the followers feed forward
      } else if (b.rw->phase() == RwPhase::Pause) {
        EXPECT_TRUE(msg.flags & SonsMessage::Paused) << "seed " << seed;  // the pause leads the rotation
      } else if (b.rw->phase() == RwPhase::Prepare) {
        saw_prepare = true;
        EXPECT_TRUE(msg.flags & SonsMessage::Paused) << "seed " << seed;
      } else if (saw_prepare) {
        EXPECT_FALSE(msg.flags & SonsMessage::Paused);
        break;
      }
      EXPECT_FALSE(b.robot.sampling);  // the brain is a supervisor: never samples
      b.robot.advance_yaw();
    }
    EXPECT_TRUE(saw_prepare) << "seed " << seed;
    aligned_runs += saw_align;
  }
  EXPECT_GT(aligned_runs, 5);
}

TEST(SonsRwBrain, HoversUntilGo) {
  FakeRobot robot;
  SonsController c(SonsParams{}, std::make_unique<RandomWalkSweep>(SonsRwParams{}, 1.0, kRadius));
  c.init(robot);
  c.step();
  EXPECT_TRUE(c.node().is_brain());
  EXPECT_FALSE(c.node().go());  // alone, before the start timeout
  EXPECT_EQ(robot.velocity_cmd, Eigen::Vector2d(0, 0));
  EXPECT_DOUBLE_EQ(robot.yaw_rate_cmd, 0);
  const auto msg = SonsMessage::decode(robot.sent.at(0).first);
  ASSERT_TRUE(msg);
  EXPECT_FALSE(msg->flags & SonsMessage::Go);
  EXPECT_TRUE(msg->flags & SonsMessage::Recruiting);
  EXPECT_EQ(msg->node, 0);
  EXPECT_EQ(msg->parent, -1);
}

// A sampling UAV follows its parent's Paused flag: payload on while the brain aligns, off during
// Prepare.
class SamplingChild : public ::testing::Test {
 protected:
  FakeUav uav{5, 9};
  SonsController controller{SonsParams{}, std::make_unique<RandomWalkSweep>(SonsRwParams{}, 1.0, kRadius)};

  // The brain's heartbeat (sender agent 0), assigning nothing.
  static SonsMessage brain_message(std::uint8_t flags) { return testing::brain_heartbeat(flags); }
  // The same as received by the child.
  static hal::RadioMessage from_brain(std::uint8_t flags, bool assign) {
    auto m = brain_message(flags);
    if (assign) m.assignments.emplace_back(5, 5);  // agent 5 -> node 5 (brain's sampling UAV at -1.5 m)
    return {0, m.encode(), std::nullopt};
  }
  void step(std::uint8_t flags, bool assign = true) {
    uav.inbox = {from_brain(flags, assign)};
    // The brain exactly where node 5's target puts it: 1.5 m to the left, 2.5 m up.
    uav.neighbour_list = {{0, {0, 1.5, 2.5}, 0}};
    uav.flight_state.altitude = 1.5;
    controller.step();
    ++uav.step_index;
  }
  void SetUp() override {
    controller.init(uav);
    step(SonsMessage::Recruiting, false);  // joins the brain
    ASSERT_EQ(controller.node().parent(), 0);
    step(SonsMessage::Recruiting);  // gets its node
    ASSERT_EQ(controller.node().node(), 5);
  }
};

TEST_F(SamplingChild, SamplesWhenTheBrainGoesAndIsNotPaused) {
  step(SonsMessage::Go);
  EXPECT_TRUE(controller.node().go());
  EXPECT_TRUE(uav.sampling);
  EXPECT_DOUBLE_EQ(uav.altitude_cmd, 1.5);
}

TEST_F(SamplingChild, PayloadOffWhileTheBrainPrepares) {
  step(SonsMessage::Go);
  ASSERT_TRUE(uav.sampling);
  step(SonsMessage::Go | SonsMessage::Paused);
  EXPECT_FALSE(uav.sampling);
  step(SonsMessage::Go);
  EXPECT_TRUE(uav.sampling);
}

TEST_F(SamplingChild, IgnoresAnAssignmentToANodeOutsideItsFormation) {
  // A parent with another formation (a misconfigured UAV) assigns node 99 of 25: the child keeps its
  // own node and goes on keeping formation.
  auto m = brain_message(SonsMessage::Go);
  m.assignments.emplace_back(5, 99);
  uav.inbox = {{0, m.encode(), std::nullopt}};
  uav.neighbour_list = {{0, {0, 1.5, 2.5}, 0}};
  controller.step();
  EXPECT_EQ(controller.node().node(), 5);
  EXPECT_TRUE(uav.sampling);
}

TEST_F(SamplingChild, DoesNotSampleBeforeGo) {
  step(SonsMessage::Recruiting);
  EXPECT_FALSE(uav.sampling);
}

TEST_F(SamplingChild, FollowsTheBrainsRotationAtTheSamplingSpeedLimit) {
  // The brain rotates at align_rate while the child samples: the child's commanded speed (its
  // tangential feed-forward) stays within the sampling limit.
  auto m = brain_message(SonsMessage::Go);
  m.yaw_rate = static_cast<float>(1 / 9.5);
  m.assignments.emplace_back(5, 5);
  uav.inbox = {{0, m.encode(), std::nullopt}};
  uav.neighbour_list = {{0, {0, 1.5, 2.5}, 0}};
  controller.step();
  EXPECT_TRUE(uav.sampling);
  EXPECT_LE(uav.velocity_cmd.norm(), 1.005 + 1e-9);
  EXPECT_NEAR(uav.velocity_cmd.norm(), 1.5 / 9.5, 1e-6);  // 1.5 m from the brain
}

}  // namespace
}  // namespace swarmsweep
