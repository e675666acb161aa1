// detect_obstacles (2.5 m horizontal, 0.5 m altitude band) and observe_neighbours (3-D range).
#include "world/test_util.hpp"
#include "swarmsweep/world/sensors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace swarmsweep::world {
namespace {

using test::uav_at;

TEST(Obstacles, PositionsAreInTheBodyFrame) {
  // Me heading north (yaw 90); the other is 1 m east (world) = 1 m to my right (body -y).
  const auto obs = detect_obstacles({uav_at(0, 0, 1.5, 90), uav_at(1, 0, 1.7)}, 0, 2.5, 0.5);
  ASSERT_EQ(obs.size(), 1u);
  EXPECT_NEAR(obs[0].x, 0.0, 1e-12);
  EXPECT_NEAR(obs[0].y, -1.0, 1e-12);
  EXPECT_NEAR(obs[0].z, 0.2, 1e-12);
}

TEST(Obstacles, RangeIsHorizontal) {
  // 2.48 m horizontally, 0.45 m up: 3-D distance 2.52 m > 2.5 m, still an obstacle.
  EXPECT_EQ(detect_obstacles({uav_at(0, 0, 1.5), uav_at(2.48, 0, 1.95)}, 0, 2.5, 0.5).size(), 1u);
}

TEST(Obstacles, BeyondRangeIsIgnored) {
  EXPECT_TRUE(detect_obstacles({uav_at(0, 0, 1.5), uav_at(0, 2.6, 1.5)}, 0, 2.5, 0.5).empty());
}

TEST(Obstacles, OutsideTheAltitudeBandIsIgnored) {
  // A supervisor-like UAV overhead (0.6 m higher) and one 0.6 m lower.
  EXPECT_TRUE(detect_obstacles({uav_at(0, 0, 1.5), uav_at(1, 0, 2.1), uav_at(0, 1, 0.9)}, 0, 2.5, 0.5).empty());
}

TEST(Obstacles, ExcludesSelf) { EXPECT_TRUE(detect_obstacles({uav_at(0, 0, 1.5)}, 0, 2.5, 0.5).empty()); }

TEST(Obstacles, ExcludesDeadUavs) {
  EXPECT_TRUE(detect_obstacles({uav_at(0, 0, 1.5), uav_at(1, 0, 1.5, 0, false)}, 0, 2.5, 0.5).empty());
}

TEST(Obstacles, NearestFirst) {
  const auto obs =
      detect_obstacles({uav_at(2, 0, 1.5), uav_at(0, 0, 1.5), uav_at(1, 0, 1.5), uav_at(-1.5, 0, 1.5)}, 1, 2.5, 0.5);
  ASSERT_EQ(obs.size(), 3u);
  EXPECT_DOUBLE_EQ(obs[0].x, 1.0);
  EXPECT_DOUBLE_EQ(obs[1].x, -1.5);
  EXPECT_DOUBLE_EQ(obs[2].x, 2.0);
}

TEST(Neighbours, RangeIsThreeDimensional) {
  // Directly overhead by 10.5 m: horizontally 0 m but 3-D out of the 10 m range.
  EXPECT_TRUE(observe_neighbours({uav_at(0, 0, 1.5), uav_at(0, 0, 12)}, 0, 10).empty());
}

TEST(Neighbours, AtExactlyTheRangeIsSeen) {
  // (8, 0) horizontally, 6 m up: 3-D distance exactly 10 m.
  EXPECT_EQ(observe_neighbours({uav_at(0, 0, 1.5), uav_at(8, 0, 7.5)}, 0, 10).size(), 1u);
}

TEST(Neighbours, IdsNearestFirstExcludingSelfAndDead) {
  const auto n = observe_neighbours(
      {uav_at(5, 0, 1.5), uav_at(0, 0, 1.5), uav_at(0, 2, 1.5), uav_at(0, -8, 1.5), uav_at(1, 0, 1.5, 0, false)}, 1,
      10);
  ASSERT_EQ(n.size(), 3u);
  EXPECT_EQ(n[0].id, 2);
  EXPECT_EQ(n[1].id, 0);
  EXPECT_EQ(n[2].id, 3);
}

TEST(Neighbours, PositionIsInTheBodyFrame) {
  // Me heading north; the other 3 m north, 2.5 m higher: straight ahead, z = +2.5.
  const auto n = observe_neighbours({uav_at(0, 0, 1.5, 90), uav_at(0, 3, 4.0)}, 0, 10);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_NEAR(n[0].position.x, 3.0, 1e-12);
  EXPECT_NEAR(n[0].position.y, 0.0, 1e-12);
  EXPECT_NEAR(n[0].position.z, 2.5, 1e-12);
}

TEST(Neighbours, RelativeYawIsWrapped) {
  // Mine 170 deg, theirs -170 deg: theirs is 20 deg counter-clockwise of mine.
  const auto n = observe_neighbours({uav_at(0, 0, 1.5, 170), uav_at(1, 0, 1.5, -170)}, 0, 10);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_NEAR(n[0].yaw, hal::deg2rad(20), 1e-12);
}

// The world hands the sensors its candidates in any order (last step's neighbours first): the
// lists must come out the same, nearest first and ties by id, above the caps too.
TEST(Sensing, TheListsDoNotDependOnTheOrderOfTheCandidates) {
  std::vector<UavState> uavs{uav_at(0, 0, 1.5)};
  for (int ring = 1; ring <= 4; ++ring) {  // four at each distance (ties), in the obstacle band
    const double r = 0.5 * ring;
    for (const auto& [x, y] : {std::pair{r, 0.0}, {-r, 0.0}, {0.0, r}, {0.0, -r}}) uavs.push_back(uav_at(x, y, 1.5));
  }
  hal::Random rng(5);
  for (int i = 0; i < 70; ++i) {  // beyond the rings: more than either cap (24 obstacles, 48 neighbours)
    const double r = rng.uniform(2.05, 2.45), a = rng.uniform(-M_PI, M_PI);
    uavs.push_back(uav_at(r * std::cos(a), r * std::sin(a), rng.uniform(1.2, 1.8), rng.uniform(-180, 180),
                          !rng.bernoulli(0.1)));
  }
  std::vector<std::size_t> order(uavs.size());
  std::iota(order.begin(), order.end(), 0);
  const hal::Rotation to_me(-uavs[0].yaw);
  std::vector<protocol::Vec3> want_obstacles, obstacles;
  std::vector<protocol::NeighbourObservation> want_neighbours, neighbours;
  detect_obstacles(uavs, 0, 2.5, 0.5, order, to_me, want_obstacles);
  observe_neighbours(uavs, 0, 10, order, to_me, want_neighbours);
  ASSERT_EQ(want_obstacles.size(), 24u);
  ASSERT_EQ(want_neighbours.size(), 48u);
  EXPECT_EQ(want_neighbours[0].id, 1);  // 0.5 m: ids 1-4, in id order
  EXPECT_EQ(want_neighbours[3].id, 4);
  for (int trial = 0; trial < 8; ++trial) {
    if (trial == 0) std::reverse(order.begin(), order.end());
    else if (trial == 1) {  // nearest first, as the world gives last step's neighbours
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return (uavs[a].position - uavs[0].position).norm() < (uavs[b].position - uavs[0].position).norm();
      });
    } else {
      for (std::size_t k = order.size() - 1; k > 0; --k) std::swap(order[k], order[rng.next() % (k + 1)]);
    }
    detect_obstacles(uavs, 0, 2.5, 0.5, order, to_me, obstacles);
    observe_neighbours(uavs, 0, 10, order, to_me, neighbours);
    ASSERT_EQ(obstacles, want_obstacles) << "trial " << trial;
    ASSERT_EQ(neighbours, want_neighbours) << "trial " << trial;
  }
}

}  // namespace
}  // namespace swarmsweep::world
