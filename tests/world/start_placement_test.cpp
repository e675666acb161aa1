// decentralised_start: 25 UAVs in the 3 m x 20 m start area, >= 1.5 m apart, headings 0-180 deg.
#include "swarmsweep/world/start_placement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace swarmsweep::world {
namespace {

std::vector<UavState> place(std::uint64_t seed, const config::StartArea& area = {}) {
  hal::Random rng(seed);
  return decentralised_start(area, 25, rng);
}

TEST(StartPlacement, DefaultAreaIsThreeByTwentyMetresOnTheSouthernBoundary) {
  const config::StartArea a;
  EXPECT_DOUBLE_EQ(a.x_max - a.x_min, 20.0);
  EXPECT_DOUBLE_EQ(a.y_max - a.y_min, 3.0);
  EXPECT_DOUBLE_EQ(a.y_min, -20.0);
  EXPECT_DOUBLE_EQ(a.x_min + a.x_max, 0.0);  // centred on the boundary's middle
}

TEST(StartPlacement, PlacesTwentyFiveUavs) { EXPECT_EQ(place(1).size(), 25u); }

TEST(StartPlacement, AllInsideTheStartAreaAtSamplingAltitude) {
  const config::StartArea a;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (const auto& u : place(seed)) {
      EXPECT_TRUE(u.position.x() >= a.x_min && u.position.x() <= a.x_max) << seed;
      EXPECT_TRUE(u.position.y() >= a.y_min && u.position.y() <= a.y_max) << seed;
      EXPECT_DOUBLE_EQ(u.position.z(), 1.5) << seed;
    }
  }
}

TEST(StartPlacement, AllAtLeastOnePointFiveMetresApart) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto uavs = place(seed);
    for (std::size_t i = 0; i < uavs.size(); ++i)
      for (std::size_t j = i + 1; j < uavs.size(); ++j)
        EXPECT_GE((uavs[i].position - uavs[j].position).norm(), 1.5) << seed << ": " << i << ", " << j;
  }
}

TEST(StartPlacement, HeadingsBetweenZeroAndOneEightyDegrees) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (const auto& u : place(seed)) {
      EXPECT_TRUE(u.yaw >= 0 && u.yaw <= M_PI) << seed << ": " << u.yaw;
    }
  }
}

TEST(StartPlacement, StartsAtRest) {
  for (const auto& u : place(3)) EXPECT_EQ(u.velocity.norm(), 0.0);
}

TEST(StartPlacement, SameSeedSamePlacement) {
  const auto a = place(42), b = place(42);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position, b[i].position) << i;
    EXPECT_EQ(a[i].yaw, b[i].yaw) << i;
  }
}

TEST(StartPlacement, DifferentSeedDifferentPlacement) { EXPECT_NE(place(1)[0].position, place(2)[0].position); }

TEST(StartPlacement, ThrowsWhenTheAreaCannotHoldThem) {
  config::StartArea tiny;
  tiny.x_min = 0, tiny.x_max = 1, tiny.y_min = 0, tiny.y_max = 1;  // at most a few 1.5 m apart
  EXPECT_THROW(place(1, tiny), std::runtime_error);
}

}  // namespace
}  // namespace swarmsweep::world
