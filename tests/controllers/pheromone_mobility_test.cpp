// PM (SPEC section 6): RB plus the pheromone response — choice probabilities, the draw, the
// 45 deg turns, straight on without pheromone ahead, and the response's inhibition windows.
#include "controllers/fake_robot.hpp"
#include "swarmsweep/controllers/pheromone_mobility.hpp"
#include "swarmsweep/hal/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace swarmsweep {
namespace {

using controllers::choice_probabilities;
using controllers::PheromoneChoice;
using controllers::PheromoneMobility;
using controllers::PmParams;
using controllers::RbParams;
using hal::deg2rad;
using hal::rad2deg;
using testing::FakeRobot;

constexpr double kPaperStep = 0.026;

// FakeRobot plus a scripted pheromone sensor.
struct PheromoneRobot : FakeRobot, hal::PheromoneSensor {
  using FakeRobot::FakeRobot;
  hal::PheromoneReading reading;
  hal::PheromoneReading read() const override { return reading; }
  const hal::PheromoneSensor* pheromone_sensor() const override { return this; }
};

PheromoneMobility pm() { return PheromoneMobility(RbParams{}, PmParams{}, kPaperStep); }

hal::BoundaryDetection edge(double distance, double normal_deg) {
  return {distance, hal::heading_vector(deg2rad(normal_deg))};
}

// Steps PM like the simulator would (yaw follows the commanded rate); a tick reports whether a turn
// was commanded.
class Driver {
 public:
  Driver(controllers::Controller& c, FakeRobot& r) : c_(c), r_(r) {}
  bool tick() {
    c_.step();
    const bool turning = r_.yaw_rate_cmd != 0.0;
    r_.advance_yaw();
    return turning;
  }
  std::int64_t until_straight(int limit = 100) {
    for (int i = 0; i < limit; ++i) {
      const std::int64_t step = r_.step_index;
      if (!tick()) return step;
    }
    ADD_FAILURE() << "the turn never ended";
    return -1;
  }
  std::int64_t until_turn(int limit = 500) {
    for (int i = 0; i < limit; ++i) {
      const std::int64_t step = r_.step_index;
      if (tick()) return step;
    }
    ADD_FAILURE() << "no turn within " << limit << " steps";
    return -1;
  }

 private:
  controllers::Controller& c_;
  FakeRobot& r_;
};

// Pheromone only ahead: p_A = 0, so an active response always turns (left or right).
constexpr hal::PheromoneReading kAheadOnly{100, 0, 0};

// ---------------------------------------------------------------------------------------------
// Probabilities and the draw

TEST(PmChoiceProbabilities, MatchHandComputedValues) {
  // ahead 1, left 2, right 3: total 6; p_A = 5/12, p_R = 3/12, p_L = 4/12.
  const auto p = choice_probabilities({1, 2, 3});
  EXPECT_DOUBLE_EQ(p.forward, 5.0 / 12);
  EXPECT_DOUBLE_EQ(p.right, 3.0 / 12);
  EXPECT_DOUBLE_EQ(p.left, 4.0 / 12);
}

TEST(PmChoiceProbabilities, FavourTheLeastMarkedDirection) {
  // ahead 4000, left 1000, right 0: total 5000; p_A = 0.1, p_R = 0.5, p_L = 0.4.
  const auto p = choice_probabilities({4000, 1000, 0});
  EXPECT_DOUBLE_EQ(p.forward, 0.1);
  EXPECT_DOUBLE_EQ(p.right, 0.5);
  EXPECT_DOUBLE_EQ(p.left, 0.4);
}

TEST(PmChoiceProbabilities, OnlyAheadMarkedSplitsBetweenLeftAndRight) {
  const auto p = choice_probabilities(kAheadOnly);
  EXPECT_DOUBLE_EQ(p.forward, 0.0);
  EXPECT_DOUBLE_EQ(p.right, 0.5);
  EXPECT_DOUBLE_EQ(p.left, 0.5);
}

TEST(PmChoiceProbabilities, SumToOne) {
  const hal::PheromoneReading readings[] = {{1, 2, 3}, {5000, 4996.2, 17}, {0.5, 0, 0}, {3, 3, 3}, {1e-3, 4000, 2}};
  for (const auto& r : readings) {
    const auto p = choice_probabilities(r);
    EXPECT_NEAR(p.forward + p.right + p.left, 1.0, 1e-12) << r.ahead << " " << r.left << " " << r.right;
  }
}

// 60000 seeded draws: the SD of a frequency is sqrt(p (1 - p) / n) <= 0.00204; allow 5 SD.
TEST(PmChoose, EmpiricalFrequenciesMatchTheProbabilities) {
  PheromoneRobot robot(2024);
  auto c = pm();
  c.init(robot);
  const hal::PheromoneReading reading{1, 2, 3};
  const auto p = choice_probabilities(reading);
  constexpr int kDraws = 60000;
  int forward = 0, right = 0, left = 0;
  for (int i = 0; i < kDraws; ++i) {
    switch (c.choose(reading)) {
      case PheromoneChoice::Forward: ++forward; break;
      case PheromoneChoice::Right: ++right; break;
      case PheromoneChoice::Left: ++left; break;
    }
  }
  const auto tolerance = [&](double q) { return 5 * std::sqrt(q * (1 - q) / kDraws); };
  EXPECT_NEAR(static_cast<double>(forward) / kDraws, p.forward, tolerance(p.forward));
  EXPECT_NEAR(static_cast<double>(right) / kDraws, p.right, tolerance(p.right));
  EXPECT_NEAR(static_cast<double>(left) / kDraws, p.left, tolerance(p.left));
}

TEST(PmChoose, NeverForwardWhenOnlyAheadIsMarked) {
  PheromoneRobot robot(5);
  auto c = pm();
  c.init(robot);
  for (int i = 0; i < 5000; ++i) ASSERT_NE(c.choose(kAheadOnly), PheromoneChoice::Forward);
}

// ---------------------------------------------------------------------------------------------
// Motion

TEST(Pm, NoPheromoneAheadMeansStraightOnEvenWithPheromoneLeftAndRight) {
  PheromoneRobot robot(3);
  auto c = pm();
  c.init(robot);
  robot.reading = {0, 4000, 2500};
  for (int k = 0; k < 50; ++k) {
    c.step();
    ASSERT_DOUBLE_EQ(robot.velocity_cmd.x(), 1.0) << "step " << k;
    ASSERT_DOUBLE_EQ(robot.yaw_rate_cmd, 0.0) << "step " << k;
    robot.advance_yaw();
  }
}

// The controller's own draw is replayed on a twin with the same seed: a Right choice turns
// -45 deg, Left +45 deg, Forward goes straight on at 1 m/s.
TEST(Pm, RightTurnsMinusFortyFiveLeftPlusFortyFiveForwardGoesOn) {
  const hal::PheromoneReading reading{300, 200, 100};
  int rights = 0, lefts = 0, forwards = 0;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    PheromoneRobot twin(seed);
    auto oracle = pm();
    oracle.init(twin);
    const PheromoneChoice choice = oracle.choose(reading);

    PheromoneRobot robot(seed);
    auto c = pm();
    c.init(robot);
    robot.reading = reading;
    Driver d(c, robot);
    const bool turned = d.tick();
    robot.reading = {};
    if (turned) d.until_straight();
    const double total_deg = rad2deg(robot.flight_state.yaw);
    switch (choice) {
      case PheromoneChoice::Right:
        ++rights;
        ASSERT_NEAR(total_deg, -45.0, 0.5) << "seed " << seed;
        break;
      case PheromoneChoice::Left:
        ++lefts;
        ASSERT_NEAR(total_deg, 45.0, 0.5) << "seed " << seed;
        break;
      case PheromoneChoice::Forward:
        ++forwards;
        ASSERT_FALSE(turned) << "seed " << seed;
        ASSERT_DOUBLE_EQ(total_deg, 0.0) << "seed " << seed;
        ASSERT_DOUBLE_EQ(robot.velocity_cmd.x(), 1.0) << "seed " << seed;
        ASSERT_FALSE(d.tick()) << "seed " << seed;  // and no turn left pending
        break;
    }
  }
  EXPECT_GT(rights, 0);
  EXPECT_GT(lefts, 0);
  EXPECT_GT(forwards, 0);
}

TEST(Pm, TurnsOnTheSpot) {
  PheromoneRobot robot(8);
  auto c = pm();
  c.init(robot);
  robot.reading = kAheadOnly;
  c.step();
  EXPECT_DOUBLE_EQ(robot.velocity_cmd.x(), 0.0);
}

TEST(Pm, RefusesToStartWithoutAPheromoneSensor) {
  FakeRobot robot;
  auto c = pm();
  EXPECT_THROW(c.init(robot), hal::MissingDevice);
}

TEST(Pm, StartsWithAPheromoneSensor) {
  PheromoneRobot robot;
  auto c = pm();
  EXPECT_NO_THROW(c.init(robot));
}

// ---------------------------------------------------------------------------------------------
// Inhibition windows: with pheromone only ahead, an active response always turns.

TEST(PmInhibition, ResponseOffForSevenStepsAfterAPheromoneTurn) {
  PheromoneRobot robot(41);
  auto c = pm();
  c.init(robot);
  robot.reading = kAheadOnly;
  Driver d(c, robot);
  ASSERT_TRUE(d.tick());
  const std::int64_t start = d.until_straight();
  const std::int64_t next = d.until_turn();
  EXPECT_EQ(next - start, 7);  // off 7 steps after the turn, on at the 8th
}

TEST(PmInhibition, ResponseActiveReportsTheWindow) {
  PheromoneRobot robot(42);
  auto c = pm();
  c.init(robot);
  robot.reading = kAheadOnly;
  Driver d(c, robot);
  d.tick();
  robot.reading = {};
  const std::int64_t start = d.until_straight();
  for (std::int64_t k = start; k < start + 6; ++k) {
    ASSERT_FALSE(c.response_active()) << "step " << k + 1;  // the clock shows the next step
    d.tick();
  }
  EXPECT_TRUE(c.response_active());  // clock at start + 7
}

TEST(PmInhibition, ResponseOffForThirteenStepsAfterABoundaryReaction) {
  PheromoneRobot robot(43);
  auto c = pm();
  c.init(robot);
  robot.reading = kAheadOnly;
  robot.edges = {edge(0.01, 180)};
  Driver d(c, robot);
  ASSERT_TRUE(d.tick());  // the boundary has priority
  robot.edges.clear();
  const std::int64_t start = d.until_straight();
  const std::int64_t next = d.until_turn();
  EXPECT_EQ(next - start, 13);
}

TEST(PmInhibition, ResponseOffForThirteenStepsAfterAnObstacleReaction) {
  PheromoneRobot robot(44);
  auto c = pm();
  c.init(robot);
  robot.reading = kAheadOnly;
  robot.obstacle_list = {{0.8, -0.3, 0}};
  Driver d(c, robot);
  ASSERT_TRUE(d.tick());
  robot.obstacle_list.clear();
  const std::int64_t start = d.until_straight();
  const std::int64_t next = d.until_turn();
  EXPECT_EQ(next - start, 13);
}

// A boundary reaction inside the 7-step window: 13 steps from the end of the boundary rotation.
TEST(PmInhibition, ABoundaryReactionDuringThePheromoneWindowExtendsIt) {
  PheromoneRobot robot(45);
  auto c = pm();
  c.init(robot);
  robot.reading = kAheadOnly;
  Driver d(c, robot);
  d.tick();
  d.until_straight();
  d.tick();
  robot.edges = {edge(0.02, 200)};
  ASSERT_TRUE(d.tick());  // start + 2
  robot.edges.clear();
  const std::int64_t start = d.until_straight();
  const std::int64_t next = d.until_turn();
  EXPECT_EQ(next - start, 13);
}

TEST(PmInhibition, AnObstacleReactionDuringThePheromoneWindowExtendsIt) {
  PheromoneRobot robot(46);
  auto c = pm();
  c.init(robot);
  robot.reading = kAheadOnly;
  Driver d(c, robot);
  d.tick();
  d.until_straight();
  for (int i = 0; i < 4; ++i) d.tick();
  robot.obstacle_list = {{1.8, 0.2, 0}};  // medium range
  ASSERT_TRUE(d.tick());  // start + 4
  robot.obstacle_list.clear();
  const std::int64_t start = d.until_straight();
  const std::int64_t next = d.until_turn();
  EXPECT_EQ(next - start, 13);
}

TEST(PmInhibition, ResponseActiveFromTheStart) {
  PheromoneRobot robot;
  auto c = pm();
  c.init(robot);
  EXPECT_TRUE(c.response_active());
}

}  // namespace
}  // namespace swarmsweep
