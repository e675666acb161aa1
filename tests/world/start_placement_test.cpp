// decentralised_start: 25 UAVs in the 3 m x 20 m strip on the paper's southern boundary, >= 1.5 m
// apart, headings 0-180 deg; in other arenas, the strip along the named edge, inside the arena.
#include "swarmsweep/world/start_placement.hpp"

#include "swarmsweep/config/config_error.hpp"
#include "swarmsweep/world/arena_start.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmsweep::world {
namespace {

const Arena kPaper = Arena::square(40);

std::vector<UavState> place(std::uint64_t seed, const config::StartArea& area = {}, const Arena& arena = kPaper,
                            int n = 25) {
  hal::Random rng(seed);
  return decentralised_start(arena, area, n, rng);
}

TEST(StartPlacement, PlacesTwentyFiveUavs) { EXPECT_EQ(place(1).size(), 25u); }

TEST(StartPlacement, ThePapersStripIsThreeByTwentyMetresOnTheMiddleOfTheSouthernBoundary) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    for (const auto& u : place(seed)) {
      EXPECT_TRUE(u.position.x() >= -10 && u.position.x() <= 10) << seed;
      EXPECT_TRUE(u.position.y() >= -20 && u.position.y() <= -17) << seed;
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

TEST(StartPlacement, AStripThatCannotHoldThemIsAOneLineErrorNamingTheKey) {
  config::StartArea tiny;
  tiny.width_m = 1, tiny.depth_m = 1;  // at most a few 1.5 m apart
  try {
    place(1, tiny);
    FAIL() << "placed 25 UAVs in 1 m^2";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("config: world.start: cannot place 25 UAVs", 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

// A triangle with a 30-degree corner at (0, 0): the strip along its long base, wider than the
// base near the corner, keeps only its part inside; headings point in, from the edge's direction.
TEST(StartPlacement, AlongAnEdgeOfAnyArenaEveryUavIsInsideAndHeadsIn) {
  const Arena triangle({{0, 0}, {60, 0}, {60, 60 * std::tan(M_PI / 6)}});
  config::StartArea strip;
  strip.edge = "2";  // the hypotenuse, from (60, 34.6) back to the corner
  strip.offset = 0.8, strip.width_m = 40, strip.depth_m = 4;
  const auto& hyp = triangle.edges()[2];
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    for (const auto& u : place(seed, strip, triangle, 20)) {
      const Eigen::Vector2d p = u.position.head<2>();
      EXPECT_TRUE(triangle.contains(p)) << seed << ": " << p.transpose();
      EXPECT_LE(hyp.signed_distance(p), 4 + 1e-9) << seed;
      const Eigen::Vector2d heading(std::cos(u.yaw), std::sin(u.yaw));
      EXPECT_GE(heading.dot(hyp.inward_normal), -1e-9) << seed;
    }
  }
}

TEST(StartPlacement, EdgesAreNamedByTheWayTheyFaceOrTheirIndex) {
  const Arena rect({{-30, -5}, {30, -5}, {30, 5}, {-30, 5}});
  EXPECT_EQ(edge_frame(rect, "south").index, 0u);
  EXPECT_EQ(edge_frame(rect, "east").index, 1u);
  EXPECT_EQ(edge_frame(rect, "north").index, 2u);
  EXPECT_EQ(edge_frame(rect, "west").index, 3u);
  EXPECT_EQ(edge_frame(rect, "longest").index, 0u);
  EXPECT_EQ(edge_frame(rect, "3").index, 3u);
  const auto f = edge_frame(rect, "north");
  EXPECT_EQ(f.origin, Eigen::Vector2d(30, 5));
  EXPECT_DOUBLE_EQ(f.length, 60);
  EXPECT_EQ(f.in, Eigen::Vector2d(0, -1));
}

}  // namespace
}  // namespace swarmsweep::world
