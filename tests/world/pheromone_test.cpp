// The virtual pheromone (SPEC section 3, PM only): 5000 units per counted cell visit, linear
// evaporation of 1 unit per paper step down to zero, read 1 m ahead / +45 deg / -45 deg of the
// heading. Also: LDR notifications reach only UAVs within their range (radio medium).
#include "world/test_util.hpp"
#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/controllers/density_reduction.hpp"
#include "swarmsweep/world/pheromone_field.hpp"
#include "swarmsweep/world/radio_medium.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmsweep::world {
namespace {

using test::command;
using test::run;
using test::uav_at;

// ---------------------------------------------------------------------------------------------
// PheromoneField on its own: a 4 m square arena, 1 m cells, origin (-2, -2).

struct FieldTest : ::testing::Test {
  Arena arena = Arena::square(4);
  CoverageGrid grid{arena, 1.0};
  PheromoneField field{grid};
};

TEST_F(FieldTest, StartsEmpty) { EXPECT_EQ(field.level({1, 2}), 0.0); }

TEST_F(FieldTest, DepositAddsToTheCell) {
  field.deposit({1, 2}, 5000);
  field.deposit({1, 2}, 5000);
  EXPECT_EQ(field.level({1, 2}), 10000.0);
}

TEST_F(FieldTest, DepositTouchesOnlyItsCell) {
  field.deposit({1, 2}, 5000);
  EXPECT_EQ(field.level({2, 2}) + field.level({1, 1}) + field.level({0, 2}) + field.level({1, 3}), 0.0);
}

TEST_F(FieldTest, EvaporationIsLinear) {
  field.deposit({3, 0}, 5000);
  field.evaporate(3.5);
  field.evaporate(3.5);
  EXPECT_EQ(field.level({3, 0}), 4993.0);
}

TEST_F(FieldTest, EvaporationFloorsAtZero) {
  field.deposit({0, 0}, 10);
  field.evaporate(4);
  field.evaporate(4);
  field.evaporate(4);
  EXPECT_EQ(field.level({0, 0}), 0.0);
}

TEST_F(FieldTest, LevelAtReadsTheCellUnderThePoint) {
  field.deposit({3, 2}, 700);  // x in [1, 2), y in [0, 1)
  EXPECT_EQ(field.level_at({1.3, 0.9}), 700.0);
}

TEST_F(FieldTest, OutsideTheArenaReadsZeroAndTakesNoDeposit) {
  field.deposit({4, 0}, 5000);  // just east of the arena
  EXPECT_EQ(field.level_at({2.5, -1.5}), 0.0);
}

// ---------------------------------------------------------------------------------------------
// The world: deposits on counted visits, evaporation per control step, the sensor.

constexpr double kPeriod = 0.1;

// PM's world as resolved from the scenario (auto -> pheromone on, 1 unit per 0.026 s paper step).
config::WorldParams pm_world(double arena_m = 4) {
  config::Scenario s;
  s.approach = "pm";
  s.world.arena_size_m = arena_m;
  return config::resolved_world(s);
}
config::WorldParams no_evaporation(double arena_m = 4) {
  auto p = pm_world(arena_m);
  p.pheromone_evaporation_per_s = 0;
  return p;
}

TEST(ResolvedWorld, PmEnablesThePheromone) { EXPECT_EQ(pm_world().pheromone_enabled, std::optional<bool>(true)); }

TEST(ResolvedWorld, EvaporationRateIsOneUnitPerPaperStep) {
  EXPECT_DOUBLE_EQ(pm_world().pheromone_evaporation_per_s, 1.0 / 0.026);
}

TEST(ResolvedWorld, OtherApproachesHaveNoPheromone) {
  config::Scenario s;
  s.approach = "ldr-random";
  EXPECT_EQ(config::resolved_world(s).pheromone_enabled, std::optional<bool>(false));
}

// A UAV hovering at (0.5, 0.5), valid from the first step: it visits cell (2, 2) once.
TEST(WorldPheromone, AVisitDepositsExactlyFiveThousandUnits) {
  World w(no_evaporation(), kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  run(w, command(0, 1.5, true), 1);
  ASSERT_EQ(w.coverage().visits({2, 2}), 1);
  EXPECT_EQ(w.pheromone().level({2, 2}), 5000.0);
}

TEST(WorldPheromone, HoveringDepositsOnlyOnce) {
  World w(no_evaporation(), kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  run(w, command(0, 1.5, true), 30);
  EXPECT_EQ(w.pheromone().level({2, 2}), 5000.0);
}

TEST(WorldPheromone, TwoVisitsAdd) {
  World w(no_evaporation(), kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  run(w, command(0, 1.5, true), 3);
  run(w, command(0, 1.5, false), 3);
  run(w, command(0, 1.5, true), 3);
  ASSERT_EQ(w.coverage().visits({2, 2}), 2);
  EXPECT_EQ(w.pheromone().level({2, 2}), 10000.0);
}

TEST(WorldPheromone, EveryCellFlownThroughGetsADeposit) {
  // From rest at (-1.5, -1.5), 0.5 m/s for 2 s: cells (0, 0) and (1, 0) are visited.
  World w(no_evaporation(), kPeriod, {uav_at(-1.5, -1.5, 1.5)}, 1);
  run(w, command(0.5, 1.5, true), 20);
  EXPECT_EQ(w.pheromone().level({0, 0}) + w.pheromone().level({1, 0}), 10000.0);
}

TEST(WorldPheromone, SamplingOffDepositsNothing) {
  World w(no_evaporation(), kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  run(w, command(0, 1.5, false), 5);
  EXPECT_EQ(w.pheromone().level({2, 2}), 0.0);
}

// The deposit is made during the substeps of the visit step and each control step's evaporation
// (rate * period = 0.1 / 0.026 units) comes after its substeps: after n steps, the visit step
// included, 5000 - n * rate * period are left.
TEST(WorldPheromone, EvaporatesOneUnitPerPaperStepLinearly) {
  const auto p = pm_world();
  World w(p, kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  const double per_step = (1.0 / 0.026) * kPeriod;
  for (int n = 1; n <= 200; ++n) {
    run(w, command(0, 1.5, true), 1);
    ASSERT_NEAR(w.pheromone().level({2, 2}), 5000.0 - n * per_step, 1e-9) << "after " << n << " steps";
  }
}

TEST(WorldPheromone, FirstReadingAfterTheVisitIsTheDepositLessOneStepOfEvaporation) {
  World w(pm_world(), kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  run(w, command(0, 1.5, true), 1);
  EXPECT_NEAR(w.pheromone().level({2, 2}), 5000.0 - 0.1 / 0.026, 1e-9);
}

TEST(WorldPheromone, EvaporationFloorsAtZero) {
  // 5000 units last 5000 * 0.026 s = 130 s = 1300 steps.
  World w(pm_world(), kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  run(w, command(0, 1.5, true), 1400);
  EXPECT_EQ(w.pheromone().level({2, 2}), 0.0);
}

TEST(WorldPheromone, StillThereJustBeforeItRunsOut) {
  World w(pm_world(), kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  run(w, command(0, 1.5, true), 1295);
  EXPECT_NEAR(w.pheromone().level({2, 2}), 5 * 0.1 / 0.026, 1e-6);
}

TEST(WorldPheromone, DisabledMeansNoSensor) {
  config::Scenario s;  // rb
  s.world.arena_size_m = 4;
  World w(config::resolved_world(s), kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  run(w, command(0, 1.5, true), 3);
  EXPECT_FALSE(w.bundle(0).pheromone.available);
}

TEST(WorldPheromone, DisabledMeansNoDeposit) {
  auto p = no_evaporation();
  p.pheromone_enabled = false;
  World w(p, kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  run(w, command(0, 1.5, true), 3);
  EXPECT_EQ(w.pheromone().level({2, 2}), 0.0);
}

TEST(WorldPheromone, EnabledMeansASensor) {
  World w(pm_world(), kPeriod, {uav_at(0.5, 0.5, 1.5)}, 1);
  run(w, command(0, 1.5, true), 1);
  EXPECT_TRUE(w.bundle(0).pheromone.available);
}

// A 10 m arena (origin (-5, -5)). Three depositing UAVs hover over cells (6, 5), (6, 6), (6, 4)
// and visit them once, twice and three times (sampling toggled); no evaporation. Two sensing UAVs
// with sampling off: S1 at (0.5, 0.5) heading 0 (+x) reads ahead (1.5, 0.5) -> (6, 5),
// left +45 deg (1.21, 1.21) -> (6, 6), right -45 deg (1.21, -0.21) -> (6, 4); S2 at (2.5, 0.5)
// heading 180 deg reads ahead (1.5, 0.5) -> (6, 5), left (225 deg) (1.79, -0.21) -> (6, 4),
// right (135 deg) (1.79, 1.21) -> (6, 6).
class SensorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    w_ = std::make_unique<World>(no_evaporation(10), kPeriod,
                                 std::vector<UavState>{uav_at(1.5, 0.5, 1.5), uav_at(1.5, 1.5, 1.5), uav_at(1.5, -0.5, 1.5),
                                                       uav_at(0.5, 0.5, 1.5, 0), uav_at(2.5, 0.5, 1.5, 180)},
                                 1);
    const auto on = command(0, 1.5, true), off = command(0, 1.5, false);
    // Phases of 2 steps; per UAV: ahead-cell, left-cell, right-cell depositors, then the sensors.
    const std::vector<std::vector<const protocol::Command*>> phases{
        {&on, &on, &on, &off, &off},   // 1st visit of all three
        {&on, &off, &off, &off, &off},  //
        {&on, &on, &on, &off, &off},   // 2nd visit of (6, 6) and (6, 4)
        {&on, &off, &off, &off, &off},  //
        {&on, &off, &on, &off, &off},  // 3rd visit of (6, 4)
    };
    for (const auto& phase : phases) {
      w_->advance(phase);
      w_->advance(phase);
    }
  }
  const protocol::PheromoneLevels& reading(std::size_t id) const { return w_->bundle(id).pheromone; }
  std::unique_ptr<World> w_;
};

TEST_F(SensorTest, DepositsAreAsScripted) {
  EXPECT_EQ(w_->pheromone().level({6, 5}), 5000.0);
  EXPECT_EQ(w_->pheromone().level({6, 6}), 10000.0);
  EXPECT_EQ(w_->pheromone().level({6, 4}), 15000.0);
}

TEST_F(SensorTest, ReadsTheCellOneMetreAhead) { EXPECT_EQ(reading(3).ahead, 5000.0); }

TEST_F(SensorTest, ReadsTheCellFortyFiveDegreesLeft) { EXPECT_EQ(reading(3).left, 10000.0); }

TEST_F(SensorTest, ReadsTheCellFortyFiveDegreesRight) { EXPECT_EQ(reading(3).right, 15000.0); }

TEST_F(SensorTest, ReadingsFollowTheHeading) {
  const auto r = reading(4);  // heading 180 deg: left and right swap cells
  EXPECT_EQ(r.ahead, 5000.0);
  EXPECT_EQ(r.left, 15000.0);
  EXPECT_EQ(r.right, 10000.0);
}

TEST_F(SensorTest, ReadsNotTheCellUnderneath) {
  // The depositor over (6, 5) has its own cell at 5000 under it and reads (7, 5) ahead: empty.
  EXPECT_EQ(reading(0).ahead, 0.0);
}

// ---------------------------------------------------------------------------------------------
// LDR notifications over the radio medium: a HighDensity payload with LDR-Random's notify range
// (10 m) reaches the UAV 9 m away and not the one 11 m away.

TEST(LdrRadio, HighDensityNotificationReachesOnlyUavsWithinTenMetres) {
  const auto params = controllers::LdrParams::random_defaults();
  ASSERT_EQ(params.notify_range_m, 10.0);
  const protocol::Broadcast notice{params.notify_range_m,
                                   {static_cast<std::uint8_t>(controllers::LdrMessage::HighDensity)}};
  hal::Random rng(1);
  RadioSettings settings;  // 10 m cap, no loss
  const auto in = deliver({{notice}, {}, {}}, {uav_at(0, 0, 1.5), uav_at(9, 0, 1.5), uav_at(0, -11, 1.5)}, settings, rng);
  ASSERT_EQ(in[1].size(), 1u);
  EXPECT_EQ(in[1][0].payload, protocol::RadioPayload{2});
  EXPECT_EQ(in[1][0].sender, 0);
  EXPECT_TRUE(in[2].empty());
}

TEST(LdrRadio, RepulsiveNotificationReachesOnlyUavsWithinFiveMetres) {
  const auto params = controllers::LdrParams::repulsive_defaults();
  const protocol::Broadcast notice{params.notify_range_m,
                                   {static_cast<std::uint8_t>(controllers::LdrMessage::HighDensity)}};
  hal::Random rng(1);
  RadioSettings settings;
  settings.sender_position = true;
  const auto in = deliver({{notice}, {}, {}}, {uav_at(0, 0, 1.5), uav_at(4.5, 0, 1.5), uav_at(5.5, 0, 1.5)}, settings, rng);
  EXPECT_EQ(in[1].size(), 1u);
  EXPECT_TRUE(in[2].empty());
}

}  // namespace
}  // namespace swarmsweep::world
