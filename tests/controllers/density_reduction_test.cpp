// LDR-Random and LDR-Repulsive (SPEC section 6): beacons every step, density detection by distinct
// ids, notifications, the two density reactions and the inhibition windows; plus the Inhibition
// helper and the paper-step conversion they rest on.
#include "controllers/fake_robot.hpp"
#include "swarmsweep/controllers/density_reduction.hpp"
#include "swarmsweep/controllers/inhibition.hpp"
#include "swarmsweep/hal/geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace swarmsweep {
namespace {

using controllers::control_steps;
using controllers::DensityReduction;
using controllers::Inhibition;
using controllers::LdrMessage;
using controllers::LdrParams;
using controllers::RbParams;
using hal::deg2rad;
using hal::rad2deg;
using hal::wrap_angle;
using testing::FakeRobot;

constexpr double kPaperStep = 0.026;  // SPEC section 7 default

// A radio that reports the sender's relative position, as LDR-Repulsive needs.
struct RepulsiveRobot : FakeRobot {
  using FakeRobot::FakeRobot;
  bool reports_sender_position() const override { return true; }
};

hal::RadioMessage beacon(int sender, std::optional<Eigen::Vector3d> position = std::nullopt) {
  return {sender, {static_cast<std::uint8_t>(LdrMessage::Beacon)}, position};
}
hal::RadioMessage notification(int sender) {
  return {sender, {static_cast<std::uint8_t>(LdrMessage::HighDensity)}, std::nullopt};
}
// One beacon from each of the senders 1 .. n.
std::vector<hal::RadioMessage> beacons_from(int n) {
  std::vector<hal::RadioMessage> inbox;
  for (int id = 1; id <= n; ++id) inbox.push_back(beacon(id));
  return inbox;
}
// The broadcasts of one kind sent in the last step, as their ranges.
std::vector<double> sent_ranges(const FakeRobot& robot, LdrMessage kind) {
  std::vector<double> ranges;
  for (const auto& [payload, range] : robot.sent) {
    if (payload == hal::Payload{static_cast<std::uint8_t>(kind)}) ranges.push_back(range);
  }
  return ranges;
}
bool sent_high_density(const FakeRobot& robot) { return !sent_ranges(robot, LdrMessage::HighDensity).empty(); }

hal::BoundaryDetection edge(double distance, double normal_deg) {
  return {distance, hal::heading_vector(deg2rad(normal_deg))};
}
const Eigen::Vector3d kObstacleLeft{0.8, 0.3, 0};  // short range, in the cone ahead

DensityReduction ldr_random() { return DensityReduction(RbParams{}, LdrParams::random_defaults(), kPaperStep); }
DensityReduction ldr_repulsive() { return DensityReduction(RbParams{}, LdrParams::repulsive_defaults(), kPaperStep); }

// Steps a controller on a FakeRobot like the simulator would (yaw follows the commanded rate) and
// records, per step, whether a turn was commanded and whether a HighDensity notification went out.
class Driver {
 public:
  struct Tick {
    std::int64_t step;
    bool turning;
    bool high_density;
  };
  Driver(controllers::Controller& c, FakeRobot& r) : c_(c), r_(r) {}

  Tick tick() {
    r_.sent.clear();
    const std::int64_t step = r_.step_index;
    c_.step();
    const Tick t{step, r_.yaw_rate_cmd != 0.0, sent_high_density(r_)};
    r_.advance_yaw();
    log_.push_back(t);
    return t;
  }
  // Steps while a turn is commanded; returns the first step that commands none (the rotation is over).
  std::int64_t until_straight(int limit = 100) {
    for (int i = 0; i < limit; ++i) {
      if (const Tick t = tick(); !t.turning) return t.step;
    }
    ADD_FAILURE() << "the turn never ended";
    return -1;
  }
  // Steps until one commands a turn; returns that step.
  std::int64_t until_turn(int limit = 500) {
    for (int i = 0; i < limit; ++i) {
      if (const Tick t = tick(); t.turning) return t.step;
    }
    ADD_FAILURE() << "no turn within " << limit << " steps";
    return -1;
  }
  // Steps in [from, to) that sent a HighDensity notification.
  int notifications_in(std::int64_t from, std::int64_t to) const {
    return static_cast<int>(std::count_if(log_.begin(), log_.end(), [&](const Tick& t) {
      return t.step >= from && t.step < to && t.high_density;
    }));
  }
  bool notified_at(std::int64_t step) const {
    return std::any_of(log_.begin(), log_.end(), [&](const Tick& t) { return t.step == step && t.high_density; });
  }

 private:
  controllers::Controller& c_;
  FakeRobot& r_;
  std::vector<Tick> log_;
};

// ---------------------------------------------------------------------------------------------
// control_steps and Inhibition

TEST(ControlSteps, FiftyPaperStepsAreThirteenControlStepsAtTenHertz) {
  EXPECT_EQ(control_steps(50, kPaperStep, 0.1), 13);  // 1.3 s
}

TEST(ControlSteps, ThreeHundredFiftyPaperStepsAreNinetyOneControlSteps) {
  EXPECT_EQ(control_steps(350, kPaperStep, 0.1), 91);  // 9.1 s
}

TEST(ControlSteps, TwentyFivePaperStepsRoundUpToSevenControlSteps) {
  EXPECT_EQ(control_steps(25, kPaperStep, 0.1), 7);  // 0.65 s -> 6.5 steps, never shorter than the paper's
}

TEST(ControlSteps, AnExactMultipleIsNotRoundedUp) {
  EXPECT_EQ(control_steps(50, kPaperStep, 0.05), 26);  // 20 Hz: 1.3 s / 0.05 s, float noise ignored
}

TEST(ControlSteps, ZeroPaperStepsAreZeroControlSteps) { EXPECT_EQ(control_steps(0, kPaperStep, 0.1), 0); }

TEST(Inhibition, ActiveWhenNothingWasScheduled) {
  const Inhibition in;
  EXPECT_TRUE(in.active(0));
}

TEST(Inhibition, OffWhileAWindowIsPendingEvenLongAfter) {
  Inhibition in;
  in.schedule(13);  // the reaction's rotation is still going on
  EXPECT_FALSE(in.active(1000));
}

TEST(Inhibition, OffForExactlyNStepsFromTheSettleStep) {
  Inhibition in;
  in.schedule(13);
  in.settle(10);
  EXPECT_FALSE(in.active(10));
  EXPECT_FALSE(in.active(22));  // 10 .. 22: 13 steps
  EXPECT_TRUE(in.active(23));
}

TEST(Inhibition, AZeroWindowDoesNotInhibit) {
  Inhibition in;
  in.schedule(0);
  in.settle(5);
  EXPECT_TRUE(in.active(5));
}

TEST(Inhibition, ALaterShorterWindowDoesNotCutALongerOneShort) {
  Inhibition in;
  in.schedule(91);
  in.settle(0);  // off 0 .. 90
  in.schedule(13);
  in.settle(5);  // would end at 17
  EXPECT_FALSE(in.active(90));
  EXPECT_TRUE(in.active(91));
}

TEST(Inhibition, ALaterLongerWindowExtendsAShorterOne) {
  Inhibition in;
  in.schedule(13);
  in.settle(0);  // off 0 .. 12
  in.schedule(91);
  in.settle(6);  // off 6 .. 96
  EXPECT_FALSE(in.active(96));
  EXPECT_TRUE(in.active(97));
}

TEST(Inhibition, TwoSchedulesBeforeASettleKeepTheLonger) {
  Inhibition in;
  in.schedule(91);
  in.schedule(13);
  in.settle(0);
  EXPECT_FALSE(in.active(90));
  EXPECT_TRUE(in.active(91));
}

// ---------------------------------------------------------------------------------------------
// Density detection and notification

TEST(LdrListen, CountsDistinctSenderIdsNotMessages) {
  const auto heard = DensityReduction::listen({beacon(7), beacon(3), beacon(7), beacon(3), beacon(3), beacon(7)});
  EXPECT_EQ(heard.beacon_ids, (std::vector<int>{3, 7}));
}

TEST(LdrListen, EachIdsFirstBeaconGivesItsPositionInIdOrder) {
  const Eigen::Vector3d first7{1, 0, 0}, second7{9, 9, 9}, first3{0, 1, 0};
  const auto heard = DensityReduction::listen({beacon(7, first7), beacon(3, first3), beacon(7, second7)});
  EXPECT_EQ(heard.beacon_ids, (std::vector<int>{3, 7}));
  EXPECT_EQ(heard.beacon_positions, (std::vector<Eigen::Vector3d>{first3, first7}));
}

TEST(LdrListen, AReusedHeardHoldsOnlyThisInbox) {
  DensityReduction::Heard heard;
  DensityReduction::listen({beacon(1, Eigen::Vector3d{1, 0, 0}), beacon(2), notification(4)}, heard);
  DensityReduction::listen({beacon(5)}, heard);
  EXPECT_EQ(heard.beacon_ids, (std::vector<int>{5}));
  EXPECT_TRUE(heard.beacon_positions.empty());
  EXPECT_FALSE(heard.notified);
}

TEST(LdrListen, ANotificationIsNoticed) {
  const auto heard = DensityReduction::listen({beacon(1), notification(2)});
  EXPECT_TRUE(heard.notified);
}

TEST(LdrListen, BeaconsAloneAreNoNotification) {
  const auto heard = DensityReduction::listen(beacons_from(6));
  EXPECT_FALSE(heard.notified);
}

TEST(LdrRandom, SixBeaconsFromTwoSendersAreNotHighDensity) {
  FakeRobot robot;
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = {beacon(1), beacon(2), beacon(1), beacon(2), beacon(1), beacon(2)};
  ldr.step();
  EXPECT_FALSE(sent_high_density(robot));
}

TEST(LdrRandom, FiveBeaconsFromFiveSendersNotifyWithinTenMetres) {
  FakeRobot robot;
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = beacons_from(5);
  ldr.step();
  EXPECT_EQ(sent_ranges(robot, LdrMessage::HighDensity), std::vector<double>{10.0});
}

TEST(LdrRandom, FourDistinctIdsAreBelowTheThreshold) {
  FakeRobot robot;
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = beacons_from(4);
  ldr.step();
  EXPECT_FALSE(sent_high_density(robot));
}

TEST(LdrRandom, FiveDistinctIdsReachTheThreshold) {
  FakeRobot robot;
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = beacons_from(5);
  ldr.step();
  EXPECT_TRUE(sent_high_density(robot));
}

TEST(LdrRepulsive, TwoDistinctIdsAreBelowTheThreshold) {
  RepulsiveRobot robot;
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  robot.inbox = beacons_from(2);
  ldr.step();
  EXPECT_FALSE(sent_high_density(robot));
}

TEST(LdrRepulsive, ThreeDistinctIdsNotifyWithinFiveMetres) {
  RepulsiveRobot robot;
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  robot.inbox = beacons_from(3);
  ldr.step();
  EXPECT_EQ(sent_ranges(robot, LdrMessage::HighDensity), std::vector<double>{5.0});
}

TEST(LdrRepulsive, FourBeaconsFromTwoSendersAreNotHighDensity) {
  RepulsiveRobot robot;
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  robot.inbox = {beacon(1), beacon(2), beacon(1), beacon(2)};
  ldr.step();
  EXPECT_FALSE(sent_high_density(robot));
}

// Every step, also while turning and while density reduction is inhibited: one beacon.
void expect_one_beacon_every_step(FakeRobot& robot, DensityReduction& ldr, double range) {
  ldr.init(robot);
  robot.inbox = beacons_from(6);
  robot.inbox.push_back(notification(9));
  for (int k = 0; k < 60; ++k) {
    robot.sent.clear();
    ldr.step();
    ASSERT_EQ(sent_ranges(robot, LdrMessage::Beacon), std::vector<double>{range}) << "step " << k;
    robot.advance_yaw();
  }
}

TEST(LdrRandom, BroadcastsOneBeaconWithinTenMetresEveryStep) {
  FakeRobot robot;
  auto ldr = ldr_random();
  expect_one_beacon_every_step(robot, ldr, 10.0);
}

TEST(LdrRepulsive, BroadcastsOneBeaconWithinFiveMetresEveryStep) {
  RepulsiveRobot robot;
  auto ldr = ldr_repulsive();
  expect_one_beacon_every_step(robot, ldr, 5.0);
}

// ---------------------------------------------------------------------------------------------
// The density reactions

TEST(LdrRandom, DensityTurnIsAlwaysClockwiseSeventyToNinetyDegrees) {
  FakeRobot robot(17);
  auto ldr = ldr_random();
  ldr.init(robot);
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 20000; ++i) {
    const auto turn = ldr.density_turn({});
    ASSERT_TRUE(turn.has_value());
    lo = std::min(lo, rad2deg(*turn));
    hi = std::max(hi, rad2deg(*turn));
  }
  EXPECT_GE(lo, -90.0);
  EXPECT_LE(hi, -70.0);
  EXPECT_LT(lo, -89.9);  // the whole range is used
  EXPECT_GT(hi, -70.1);
}

// The rotation actually flown after a notification, over many seeds: clockwise (negative yaw),
// 70 .. 90 deg (to the controller's 0.5 deg heading tolerance), never the long way round.
TEST(LdrRandom, NotifiedUavRotatesClockwiseSeventyToNinetyDegrees) {
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    FakeRobot robot(seed);
    auto ldr = ldr_random();
    ldr.init(robot);
    robot.flight_state.yaw = 0.4;
    robot.inbox = {notification(3)};
    Driver d(ldr, robot);
    ASSERT_TRUE(d.tick().turning) << "seed " << seed;
    robot.inbox.clear();
    d.until_straight();
    const double total_deg = rad2deg(robot.flight_state.yaw - 0.4);  // FakeRobot's yaw is not wrapped
    ASSERT_LE(total_deg, -70.0 + 0.5) << "seed " << seed;
    ASSERT_GE(total_deg, -90.0 - 0.5) << "seed " << seed;
  }
}

TEST(LdrRandom, ANotificationWithoutHighDensityStillTriggersTheTurn) {
  FakeRobot robot;
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = {notification(4)};
  ldr.step();
  EXPECT_LT(robot.yaw_rate_cmd, 0.0);  // clockwise, on the spot
}

// Neighbours at body-frame positions `mean + offsets` (the offsets cancel), so their mean is `mean`.
std::vector<hal::RadioMessage> neighbours_around(const Eigen::Vector2d& mean) {
  const Eigen::Vector3d m{mean.x(), mean.y(), 0.2};
  return {beacon(1, m + Eigen::Vector3d{0.6, 0.0, 0}), beacon(2, m + Eigen::Vector3d{-0.3, 0.5, 0}),
          beacon(3, m + Eigen::Vector3d{-0.3, -0.5, 0}), notification(4)};
}

// Runs LDR-Repulsive from yaw0 with neighbours around `mean` until its turn is over; the total
// rotation flown (unwrapped), in degrees.
double repulsive_rotation_deg(const Eigen::Vector2d& mean, double yaw0 = 0.7) {
  RepulsiveRobot robot;
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  robot.flight_state.yaw = yaw0;
  robot.inbox = neighbours_around(mean);
  Driver d(ldr, robot);
  d.tick();
  robot.inbox.clear();
  d.until_straight();
  return rad2deg(robot.flight_state.yaw - yaw0);
}

TEST(LdrRepulsive, EndsFacingDirectlyAwayFromTheNeighboursMeanPosition) {
  for (int bearing_deg = -177; bearing_deg <= 180; bearing_deg += 11) {
    const Eigen::Vector2d mean = 2.0 * hal::heading_vector(deg2rad(bearing_deg));
    const double expected = rad2deg(std::atan2(-mean.y(), -mean.x()));
    const double change = repulsive_rotation_deg(mean);
    ASSERT_NEAR(rad2deg(wrap_angle(deg2rad(change - expected))), 0.0, 1.0) << "neighbours at " << bearing_deg << " deg";
  }
}

TEST(LdrRepulsive, TakesTheShortestRotation) {
  for (int bearing_deg = -177; bearing_deg <= 180; bearing_deg += 11) {
    const Eigen::Vector2d mean = 1.5 * hal::heading_vector(deg2rad(bearing_deg));
    const double total = repulsive_rotation_deg(mean);
    const double away = rad2deg(std::atan2(-mean.y(), -mean.x()));  // in (-180, 180]
    ASSERT_LE(std::abs(total), 180.0 + 0.5) << "neighbours at " << bearing_deg << " deg";
    ASSERT_NEAR(total, away, 1.0) << "neighbours at " << bearing_deg << " deg";  // same way round
  }
}

TEST(LdrRepulsive, NeighboursAheadLeftMakeItTurnClockwiseToFaceBackRight) {
  // Mean at (1, 1): away is -135 deg, the shortest way is clockwise.
  EXPECT_NEAR(repulsive_rotation_deg({1, 1}), -135.0, 1.0);
}

TEST(LdrRepulsive, DensityTurnUsesTheMeanOfTheBeaconPositions) {
  RepulsiveRobot robot;
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  const auto heard = DensityReduction::listen(
      {beacon(1, Eigen::Vector3d{2, 0, 0}), beacon(2, Eigen::Vector3d{0, 2, 0}), beacon(3, Eigen::Vector3d{1, 1, 0})});
  const auto turn = ldr.density_turn(heard);
  ASSERT_TRUE(turn.has_value());
  EXPECT_NEAR(rad2deg(*turn), -135.0, 1e-9);  // mean (1, 1)
}

TEST(LdrRepulsive, RefusesToStartWhenTheRadioCannotTellSenderPositions) {
  FakeRobot robot;  // reports_sender_position() == false
  auto ldr = ldr_repulsive();
  EXPECT_THROW(ldr.init(robot), hal::MissingDevice);
}

TEST(LdrRepulsive, StartsWhenTheRadioTellsSenderPositions) {
  RepulsiveRobot robot;
  auto ldr = ldr_repulsive();
  EXPECT_NO_THROW(ldr.init(robot));
}

TEST(LdrRandom, StartsWithoutSenderPositions) {
  FakeRobot robot;
  auto ldr = ldr_random();
  EXPECT_NO_THROW(ldr.init(robot));
}

// ---------------------------------------------------------------------------------------------
// Inhibition windows, driven through the controller. The inbox holds a notification and enough
// beacons throughout: whenever density reduction is active, the UAV notifies and turns again.

std::vector<hal::RadioMessage> crowded_random() {
  auto inbox = beacons_from(5);
  inbox.push_back(notification(9));
  return inbox;
}
std::vector<hal::RadioMessage> crowded_repulsive() { return neighbours_around({1.0, 0.5}); }

struct Window {
  std::int64_t start;  // first step after the rotation
  std::int64_t next;   // step at which the UAV reacts to a notification again
  int notifications;   // HighDensity broadcasts in [start, next)
  bool notified_at_next;
};

// After a reaction started in the last tick (its cause already removed): the step its rotation
// is over, and the next density reaction.
Window measure(Driver& d) {
  Window w;
  w.start = d.until_straight();
  w.next = d.until_turn();
  w.notifications = d.notifications_in(w.start, w.next);
  w.notified_at_next = d.notified_at(w.next);
  return w;
}

TEST(LdrRandomInhibition, OffForThirteenStepsAfterTheNotificationRotation) {
  FakeRobot robot(21);
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = crowded_random();
  Driver d(ldr, robot);
  ASSERT_TRUE(d.tick().turning);  // the notification reaction
  const Window w = measure(d);
  EXPECT_EQ(w.next - w.start, 13);  // off for 13 steps, on again at the 14th
  EXPECT_EQ(w.notifications, 0);
  EXPECT_TRUE(w.notified_at_next);
}

TEST(LdrRandomInhibition, DensityReductionActiveReportsTheWindow) {
  FakeRobot robot(22);
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = {notification(9)};
  Driver d(ldr, robot);
  d.tick();
  robot.inbox.clear();
  const std::int64_t start = d.until_straight();
  // After each tick the robot's clock shows the next step: inactive until start + 13.
  for (std::int64_t k = start; k < start + 12; ++k) {
    ASSERT_FALSE(ldr.density_reduction_active()) << "step " << k + 1;
    d.tick();
  }
  EXPECT_TRUE(ldr.density_reduction_active());  // clock at start + 13
}

TEST(LdrRandomInhibition, OffForNinetyOneStepsAfterAnObstacleReaction) {
  FakeRobot robot(23);
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = crowded_random();
  robot.obstacle_list = {kObstacleLeft};
  Driver d(ldr, robot);
  ASSERT_TRUE(d.tick().turning);  // the obstacle reaction (it has priority over the notification)
  robot.obstacle_list.clear();
  const Window w = measure(d);
  EXPECT_EQ(w.next - w.start, 91);
  EXPECT_EQ(w.notifications, 0);
  EXPECT_TRUE(w.notified_at_next);
}

TEST(LdrRandomInhibition, OffForNinetyOneStepsAfterABoundaryReaction) {
  FakeRobot robot(24);
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = crowded_random();
  robot.edges = {edge(0.01, 180)};  // edge ahead, flying out
  Driver d(ldr, robot);
  ASSERT_TRUE(d.tick().turning);
  robot.edges.clear();
  const Window w = measure(d);
  EXPECT_EQ(w.next - w.start, 91);
  EXPECT_EQ(w.notifications, 0);
  EXPECT_TRUE(w.notified_at_next);
}

// An obstacle reaction inside the 13-step window: 91 steps from the end of the obstacle rotation.
TEST(LdrRandomInhibition, AnObstacleReactionDuringTheNotificationWindowExtendsIt) {
  FakeRobot robot(25);
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = crowded_random();
  Driver d(ldr, robot);
  d.tick();
  const std::int64_t start = d.until_straight();
  d.tick();
  d.tick();
  robot.obstacle_list = {kObstacleLeft};
  const auto obstacle = d.tick();  // step start + 3, inside the window
  ASSERT_TRUE(obstacle.turning);
  ASSERT_FALSE(obstacle.high_density);
  robot.obstacle_list.clear();
  const Window w = measure(d);
  EXPECT_EQ(w.next - w.start, 91);
  EXPECT_EQ(d.notifications_in(start, w.next), 0);
}

TEST(LdrRandomInhibition, ABoundaryReactionDuringTheNotificationWindowExtendsIt) {
  FakeRobot robot(26);
  auto ldr = ldr_random();
  ldr.init(robot);
  robot.inbox = crowded_random();
  Driver d(ldr, robot);
  d.tick();
  d.until_straight();
  for (int i = 0; i < 5; ++i) d.tick();
  robot.edges = {edge(0.02, 150)};
  ASSERT_TRUE(d.tick().turning);
  robot.edges.clear();
  const Window w = measure(d);
  EXPECT_EQ(w.next - w.start, 91);
}

TEST(LdrRepulsiveInhibition, OffForNinetyOneStepsAfterTheRepulsiveRotation) {
  RepulsiveRobot robot(31);
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  robot.inbox = crowded_repulsive();
  Driver d(ldr, robot);
  ASSERT_TRUE(d.tick().turning);
  const Window w = measure(d);
  EXPECT_EQ(w.next - w.start, 91);
  EXPECT_EQ(w.notifications, 0);
  EXPECT_TRUE(w.notified_at_next);
}

TEST(LdrRepulsiveInhibition, OffForNinetyOneStepsAfterAnObstacleReaction) {
  RepulsiveRobot robot(32);
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  robot.inbox = crowded_repulsive();
  robot.obstacle_list = {kObstacleLeft};
  Driver d(ldr, robot);
  ASSERT_TRUE(d.tick().turning);
  robot.obstacle_list.clear();
  const Window w = measure(d);
  EXPECT_EQ(w.next - w.start, 91);
  EXPECT_EQ(w.notifications, 0);
  EXPECT_TRUE(w.notified_at_next);
}

// No notification in the inbox, but high density: detection is on again at the very first step
// after the boundary rotation.
TEST(LdrRepulsiveInhibition, ABoundaryReactionDoesNotInhibitDensityReduction) {
  RepulsiveRobot robot(33);
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  robot.inbox = beacons_from(3);
  robot.edges = {edge(0.01, 180)};
  Driver d(ldr, robot);
  ASSERT_TRUE(d.tick().turning);
  robot.edges.clear();
  const std::int64_t start = d.until_straight();
  EXPECT_TRUE(d.notified_at(start));
}

TEST(LdrRepulsiveInhibition, ReactsToANotificationRightAfterABoundaryRotation) {
  RepulsiveRobot robot(34);
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  robot.edges = {edge(0.01, 180)};
  Driver d(ldr, robot);
  ASSERT_TRUE(d.tick().turning);
  robot.edges.clear();
  d.until_straight();
  robot.inbox = crowded_repulsive();
  EXPECT_TRUE(d.tick().turning);  // the step after the rotation: the repulsive turn
}

// A boundary reaction (no window of its own) inside the 91-step window does not shorten it.
TEST(LdrRepulsiveInhibition, ABoundaryReactionDuringTheWindowDoesNotCutItShort) {
  RepulsiveRobot robot(35);
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  robot.inbox = crowded_repulsive();
  Driver d(ldr, robot);
  d.tick();
  const std::int64_t start = d.until_straight();
  for (int i = 0; i < 5; ++i) d.tick();
  robot.edges = {edge(0.01, 180)};
  ASSERT_TRUE(d.tick().turning);
  robot.edges.clear();
  d.until_straight();
  const std::int64_t next = d.until_turn();
  EXPECT_EQ(next - start, 91);
}

// An obstacle reaction inside the 91-step window restarts it from the end of the obstacle rotation.
TEST(LdrRepulsiveInhibition, AnObstacleReactionDuringTheWindowExtendsIt) {
  RepulsiveRobot robot(36);
  auto ldr = ldr_repulsive();
  ldr.init(robot);
  robot.inbox = crowded_repulsive();
  Driver d(ldr, robot);
  d.tick();
  d.until_straight();
  for (int i = 0; i < 30; ++i) d.tick();
  robot.obstacle_list = {kObstacleLeft};
  ASSERT_TRUE(d.tick().turning);
  robot.obstacle_list.clear();
  const Window w = measure(d);
  EXPECT_EQ(w.next - w.start, 91);
}

}  // namespace
}  // namespace swarmsweep
