// The formed SoNS starts, placed relative to the arena: the paper's poses in its square, and in any
// other convex arena a line whose every node is inside, or a one-line error naming the key.
#include "swarmsweep/world/arena_start.hpp"

#include "swarmsweep/config/config_error.hpp"
#include "swarmsweep/hal/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmsweep::world {
namespace {

const auto kLine = controllers::Formation::caterpillar({});  // 25 nodes, 19 m of sampling line

FormedPose pose(const Arena& arena, const std::string& approach, config::SonsStart start = {}, std::uint64_t seed = 1,
                const controllers::Formation& formation = kLine) {
  hal::Random rng(seed);
  return formed_pose(arena, formation, start, approach, true, formation.size(), rng);
}

double least_clearance(const Arena& arena, const FormedPose& p, const controllers::Formation& formation = kLine) {
  double least = INFINITY;
  for (int k = 0; k < formation.size(); ++k) {
    const Eigen::Vector2d node = p.brain + hal::rotate(formation.offset_from(0, k), p.yaw);
    for (const auto& e : arena.edges()) least = std::min(least, e.signed_distance(node));
  }
  return least;
}

TEST(FormedStartInArena, ThePapersSonsBsAndArwBrainIsAt10ByMinus19Point5FacingNorth) {
  for (const char* approach : {"sons-bs", "sons-arw"}) {
    const auto p = pose(Arena::square(40), approach);
    EXPECT_EQ(p.brain, Eigen::Vector2d(10, -19.5)) << approach;
    EXPECT_EQ(p.yaw, hal::deg2rad(90)) << approach;
  }
}

TEST(FormedStartInArena, ThePapersSonsRwBrainIsAtTheSouthEastCornerHeadingInward) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto p = pose(Arena::square(40), "sons-rw", {}, seed);
    EXPECT_EQ(p.brain, Eigen::Vector2d(20, -20));
    EXPECT_TRUE(p.yaw >= M_PI / 2 && p.yaw <= M_PI) << p.yaw;
  }
}

TEST(FormedStartInArena, SonsBsShiftingRightStartsAtTheOtherEnd) {
  hal::Random rng(1);
  const auto p = formed_pose(Arena::square(40), kLine, {}, "sons-bs", false, 25, rng);
  EXPECT_EQ(p.brain, Eigen::Vector2d(-10, -19.5));
}

// Acute corners, a narrow rectangle, a random-looking convex polygon with two nearly parallel
// adjacent edges: every formed start is inside by inset_m, whichever edge it starts on.
TEST(FormedStartInArena, EveryNodeIsInsideInArenasOtherThanTheSquare) {
  const std::vector<Arena> arenas = {
      Arena({{0, 0}, {60, 0}, {60, 60 * std::tan(M_PI / 6)}}),               // a 30-degree corner
      Arena({{-40, -10}, {40, -10}, {40, 10}, {-40, 10}}),                   // 4:1
      Arena({{-20, -25}, {25, -22}, {32, -5}, {34.5, 3}, {5, 30}, {-28, 5}}),  // 6 sides, 5 degrees at (32, -5)
  };
  for (std::size_t a = 0; a < arenas.size(); ++a) {
    for (std::size_t edge = 0; edge < arenas[a].edges().size(); ++edge) {
      config::SonsStart start;
      start.edge = std::to_string(edge);
      start.rw_brain = "inside";
      for (const char* approach : {"sons-bs", "sons-arw", "sons-rw"}) {
        try {
          const auto p = pose(arenas[a], approach, start, 3);
          EXPECT_GE(least_clearance(arenas[a], p), 0.5 - 1e-6) << "arena " << a << " edge " << edge << " " << approach;
        } catch (const config::ConfigError& e) {
          // Only an edge too short for the line may refuse it.
          EXPECT_LT((arenas[a].edges()[edge].b - arenas[a].edges()[edge].a).norm(), 21.0) << e.what();
        }
      }
    }
  }
}

TEST(FormedStartInArena, ALineThatDoesNotFitIsAOneLineErrorNamingTheKey) {
  try {
    pose(Arena::square(16), "sons-arw");
    FAIL() << "a 19 m line fitted a 16 m arena";
  } catch (const config::ConfigError& e) {
    const std::string text = e.what();
    EXPECT_EQ(text.rfind("config: world.sons_start.edge: the formed SoNS line", 0), 0u) << text;
    EXPECT_NE(text.find("16.0 m"), std::string::npos) << text;
    EXPECT_EQ(text.find('\n'), std::string::npos);
  }
}

TEST(FormedStartInArena, OnlyThePlacedNodesMustFit) {
  hal::Random rng(1);
  // 3 agents of the 25-node line: the brain and its left-hand supervisors, 8 m of it.
  EXPECT_NO_THROW(formed_pose(Arena::square(16), kLine, {}, "sons-arw", true, 3, rng));
}

}  // namespace
}  // namespace swarmsweep::world
