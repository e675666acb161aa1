// The visit rule: sampling on, altitude 1.5 +- 0.1 m, horizontal speed <= 1 m/s * 1.01.
#include "world/test_util.hpp"

#include <gtest/gtest.h>

namespace swarmsweep::world {
namespace {

using test::command;
using test::run;
using test::uav_at;

// A 4 m square arena (cells of 1 m, origin (-2,-2)), 10 Hz.
World small_world(UavState start) {
  config::WorldParams p;
  p.arena_size_m = 4;
  return World(p, 0.1, {start}, 1);
}

UavState moving(double x, double y, double z, double vx) {
  auto s = uav_at(x, y, z);
  s.velocity = {vx, 0, 0};
  return s;
}

TEST(Validity, ValidUavCountsTheCellsItFliesThrough) {
  // From rest at x = -1.5, 0.5 m/s (reached after 0.25 s): x(2 s) = -1.5 + 0.0625 + 0.875 = -0.56,
  // so cells ix 0 and 1 are visited.
  World w = small_world(uav_at(-1.5, -1.5, 1.5));
  run(w, command(0.5, 1.5, true), 20);
  EXPECT_EQ(w.coverage().covered_cells(), 2u);
}

TEST(Validity, SamplingOffGivesNoVisits) {
  World w = small_world(uav_at(-1.5, -1.5, 1.5));
  run(w, command(0.5, 1.5, false), 20);
  EXPECT_EQ(w.coverage().covered_cells(), 0u);
}

TEST(Validity, AltitudeOutsideToleranceGivesNoVisits) {
  World w = small_world(uav_at(-1.5, -1.5, 1.7));  // 0.2 m above 1.5
  run(w, command(0.5, 1.7, true), 20);
  EXPECT_EQ(w.coverage().covered_cells(), 0u);
}

TEST(Validity, AltitudeBelowToleranceGivesNoVisits) {
  World w = small_world(uav_at(-1.5, -1.5, 1.3));
  run(w, command(0.5, 1.3, true), 20);
  EXPECT_EQ(w.coverage().covered_cells(), 0u);
}

TEST(Validity, AltitudeJustInsideToleranceIsValid) {
  World w = small_world(uav_at(-1.5, -1.5, 1.59));
  run(w, command(0.5, 1.59, true), 20);
  EXPECT_EQ(w.coverage().covered_cells(), 2u);
}

TEST(Validity, SpeedTwoMetresPerSecondGivesNoVisits) {
  // Already at 2 m/s: from x = -1.8 it crosses ix 0 -> 1 -> 2 in 0.5 s without a visit.
  World w = small_world(moving(-1.8, -1.5, 1.5, 2.0));
  run(w, command(2.0, 1.5, true), 5);
  EXPECT_EQ(w.coverage().covered_cells(), 0u);
}

TEST(Validity, SpeedJustAboveOnePercentToleranceGivesNoVisits) {
  World w = small_world(moving(-1.8, -1.5, 1.5, 1.02));
  run(w, command(1.02, 1.5, true), 10);
  EXPECT_EQ(w.coverage().covered_cells(), 0u);
}

TEST(Validity, SpeedWithinOnePercentToleranceIsValid) {
  // 1.005 m/s for 1 s from x = -1.8: x = -0.795, cells ix 0 and 1.
  World w = small_world(moving(-1.8, -1.5, 1.5, 1.005));
  run(w, command(1.005, 1.5, true), 10);
  EXPECT_EQ(w.coverage().covered_cells(), 2u);
}

TEST(Validity, CurrentCellCountedWhenSamplingTurnsOn) {
  // Hovering at (0.5, 0.5): cell (2,2). Sampling off for 3 steps, then on for 3 steps.
  World w = small_world(uav_at(0.5, 0.5, 1.5));
  run(w, command(0, 1.5, false), 3);
  run(w, command(0, 1.5, true), 3);
  EXPECT_EQ(w.coverage().visits({2, 2}), 1);  // once on becoming valid, not once per step
}

TEST(Validity, CurrentCellCountedWhenClimbingIntoTheBand) {
  // From 1.0 m at 1 m/s climb: 1.4 m (valid) after 0.4 s; hovering, sampling on throughout.
  World w = small_world(uav_at(0.5, 0.5, 1.0));
  run(w, command(0, 1.5, true), 6);
  EXPECT_EQ(w.coverage().visits({2, 2}), 1);
}

TEST(Validity, CurrentCellCountedAgainEachTimeTheUavBecomesValid) {
  World w = small_world(uav_at(0.5, 0.5, 1.5));
  run(w, command(0, 1.5, true), 3);
  run(w, command(0, 1.5, false), 3);
  run(w, command(0, 1.5, true), 3);
  EXPECT_EQ(w.coverage().visits({2, 2}), 2);
}

TEST(Validity, FirstCommandTakesEffectWithAdvance) {
  // Before any advance the sampling payload is off: a UAV that starts valid has visited nothing.
  World w = small_world(uav_at(0.5, 0.5, 1.5));
  EXPECT_EQ(w.coverage().covered_cells(), 0u);
}

TEST(Validity, DeadUavCountsNothing) {
  World w = small_world(uav_at(-1.5, -1.5, 1.5));
  w.remove_uav(0);
  run(w, command(0.5, 1.5, true), 20);
  EXPECT_EQ(w.coverage().covered_cells(), 0u);
}

}  // namespace
}  // namespace swarmsweep::world
