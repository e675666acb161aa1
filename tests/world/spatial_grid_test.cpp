// SpatialGrid: its candidates hold every UAV in range, and sensing, radio and the minimum
// separation built on it give exactly what a loop over every UAV gives, on random swarms,
// clustered swarms and UAVs placed on cell boundaries.
#include "world/test_util.hpp"
#include "swarmsweep/world/radio_medium.hpp"
#include "swarmsweep/world/sensors.hpp"
#include "swarmsweep/world/spatial_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace swarmsweep::world {
namespace {

using test::uav_at;

std::vector<UavState> random_swarm(hal::Random& rng, int n, double side, double dead_fraction = 0.1) {
  std::vector<UavState> uavs;
  for (int i = 0; i < n; ++i) {
    uavs.push_back(uav_at(rng.uniform(-side / 2, side / 2), rng.uniform(-side / 2, side / 2), rng.uniform(1, 2.5),
                          rng.uniform(-180, 180), !rng.bernoulli(dead_fraction)));
  }
  return uavs;
}

// Exactly on multiples of the cell side, from the grid's origin (the lowest x and y).
std::vector<UavState> on_cell_boundaries(double cell) {
  std::vector<UavState> uavs;
  for (int ix = 0; ix < 5; ++ix) {
    for (int iy = 0; iy < 5; ++iy) uavs.push_back(uav_at(ix * cell, iy * cell, 1.5));
  }
  uavs.push_back(uav_at(2 * cell + 1e-12, 2 * cell - 1e-12, 1.5));
  uavs.push_back(uav_at(cell - 1e-9, 3 * cell + 1e-9, 1.5));
  return uavs;
}

std::vector<std::size_t> brute_force(const std::vector<UavState>& uavs, const Eigen::Vector2d& p, double r) {
  std::vector<std::size_t> in;
  for (std::size_t j = 0; j < uavs.size(); ++j) {
    if (uavs[j].alive && (uavs[j].position.head<2>() - p).norm() <= r) in.push_back(j);
  }
  return in;
}

void expect_candidates_cover(const std::vector<UavState>& uavs, double cell, double r) {
  SpatialGrid grid(cell);
  grid.rebuild(uavs);
  std::vector<std::size_t> got, unsorted;
  for (std::size_t i = 0; i < uavs.size(); ++i) {
    grid.candidates(uavs[i].position.head<2>(), r, got);
    ASSERT_TRUE(std::is_sorted(got.begin(), got.end()));
    // Sorted by a sort (a few candidates) or by marks (many): the unsorted query's set, ordered.
    grid.candidates(uavs[i].position.head<2>(), r, unsorted, false);
    std::sort(unsorted.begin(), unsorted.end());
    ASSERT_EQ(got, unsorted);
    ASSERT_EQ(std::adjacent_find(got.begin(), got.end()), got.end()) << "an id twice";
    for (const auto j : got) ASSERT_TRUE(uavs[j].alive) << "dead UAV " << j << " is a candidate";
    for (const auto j : brute_force(uavs, uavs[i].position.head<2>(), r)) {
      ASSERT_TRUE(std::binary_search(got.begin(), got.end(), j)) << "UAV " << j << " in range of " << i << " missed";
    }
  }
}

TEST(SpatialGrid, CandidatesHoldEveryUavInRangeOnRandomSwarms) {
  hal::Random rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const auto uavs = random_swarm(rng, 200, rng.uniform(5, 300));
    expect_candidates_cover(uavs, 10, rng.uniform(0, 10));
    expect_candidates_cover(uavs, 10, rng.uniform(10, 60));  // radius beyond the cell: more cells
  }
}

TEST(SpatialGrid, CandidatesHoldEveryUavInRangeOnCellBoundaries) {
  const auto uavs = on_cell_boundaries(10);
  for (const double r : {0.0, 1e-12, 9.999999, 10.0, 10.000001, 20.0}) expect_candidates_cover(uavs, 10, r);
}

TEST(SpatialGrid, AQueryOverTheWholeGridGivesEveryLiveUavInIdOrder) {
  // A tight swarm (a formation) and a long range: the query's box holds every cell.
  hal::Random rng(11);
  const auto uavs = random_swarm(rng, 40, 12, 0.2);
  std::vector<std::size_t> live;
  for (std::size_t j = 0; j < uavs.size(); ++j) {
    if (uavs[j].alive) live.push_back(j);
  }
  SpatialGrid grid(3);
  grid.rebuild(uavs);
  std::vector<std::size_t> got;
  for (const bool sorted : {true, false}) {
    grid.candidates({0, 0}, 40, got, sorted);
    if (!sorted) std::sort(got.begin(), got.end());
    EXPECT_EQ(got, live);
  }
  expect_candidates_cover(uavs, 3, 40);
  expect_candidates_cover(uavs, 3, 8);  // most of the grid: rows of cells, then ordered
}

TEST(SpatialGrid, QueriesOutsideTheSwarmsExtentAreClamped) {
  const auto uavs = on_cell_boundaries(10);
  SpatialGrid grid(10);
  grid.rebuild(uavs);
  std::vector<std::size_t> got;
  grid.candidates({-15, -15}, 25, got);  // the UAV at (0, 0) is 21.2 m away
  EXPECT_TRUE(std::binary_search(got.begin(), got.end(), std::size_t{0}));
  grid.candidates({1e6, 1e6}, 5, got);
  EXPECT_EQ(brute_force(uavs, {1e6, 1e6}, 5).size(), 0u);
}

TEST(SpatialGrid, ASwarmSpreadFarApartKeepsTheGridSmall) {
  // One UAV 100 km away: the cells grow rather than the grid.
  std::vector<UavState> uavs{uav_at(0, 0, 1.5), uav_at(1, 0, 1.5), uav_at(1e5, 1e5, 1.5)};
  SpatialGrid grid(10);
  grid.rebuild(uavs);
  EXPECT_GT(grid.cell_m(), 10.0);
  expect_candidates_cover(uavs, 10, 5);
}

TEST(SpatialGrid, EmptyAndAllDeadSwarmsHaveNoCandidates) {
  SpatialGrid grid(10);
  std::vector<std::size_t> got{1, 2};
  grid.rebuild({});
  grid.candidates({0, 0}, 100, got);
  EXPECT_TRUE(got.empty());
  grid.rebuild({uav_at(0, 0, 1.5, 0, false)});
  grid.candidates({0, 0}, 100, got);
  EXPECT_TRUE(got.empty());
}

TEST(SpatialGrid, RejectsACellThatIsNotPositive) {
  EXPECT_THROW(SpatialGrid(0), std::invalid_argument);
  EXPECT_THROW(SpatialGrid(-1), std::invalid_argument);
}

// Sensing through the grid and sensing every UAV: the same observations in the same order.
TEST(SpatialGrid, SensingThroughTheGridEqualsBruteForce) {
  hal::Random rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    auto uavs = trial % 2 ? random_swarm(rng, 150, 60) : random_swarm(rng, 80, 12);  // sparse, then crowded
    if (trial == 4) uavs = on_cell_boundaries(10);
    SpatialGrid grid(10);
    grid.rebuild(uavs);
    std::vector<std::size_t> near;
    std::vector<protocol::Vec3> obstacles;
    std::vector<protocol::NeighbourObservation> neighbours;
    for (std::size_t i = 0; i < uavs.size(); ++i) {
      grid.candidates(uavs[i].position.head<2>(), 10, near, false);  // unsorted, as the world asks
      const hal::Rotation to_me(-uavs[i].yaw);
      detect_obstacles(uavs, i, 2.5, 0.5, near, to_me, obstacles);
      observe_neighbours(uavs, i, 10, near, to_me, neighbours);
      ASSERT_EQ(obstacles, detect_obstacles(uavs, i, 2.5, 0.5));
      ASSERT_EQ(neighbours, observe_neighbours(uavs, i, 10));
    }
  }
}

TEST(SpatialGrid, RadioThroughTheGridEqualsBruteForceWithTheSameLossDraws) {
  hal::Random placement(3);
  for (int trial = 0; trial < 20; ++trial) {
    const auto uavs = trial == 0 ? on_cell_boundaries(10) : random_swarm(placement, 120, 50);
    std::vector<std::vector<protocol::Broadcast>> out(uavs.size());
    for (std::size_t s = 0; s < uavs.size(); s += 2) {
      out[s] = {{placement.uniform(0, 12), {1}}, {placement.uniform(0, 6), {2, 3}}};
    }
    const RadioSettings settings{10, 0.3, true};
    SpatialGrid grid(10);
    grid.rebuild(uavs);
    hal::Random a(99), b(99);
    ASSERT_EQ(deliver(out, uavs, settings, a, &grid), deliver(out, uavs, settings, b));
    EXPECT_EQ(a.uniform01(), b.uniform01()) << "the loss draws differ in number";
    // Without loss the grid's receivers come in no particular order: the inboxes are the same.
    const RadioSettings lossless{10, 0, true};
    hal::Random e(99), f(99);
    ASSERT_EQ(deliver(out, uavs, lossless, e, &grid), deliver(out, uavs, lossless, f));
    // Sender positions from each receiver's rotation, computed once (as the world does): the same.
    std::vector<hal::Rotation> frames;
    for (const auto& u : uavs) frames.emplace_back(-u.yaw);
    std::vector<std::vector<protocol::ReceivedMessage>> with_frames;
    hal::Random c(99), d(99);
    deliver(out, uavs, settings, c, &grid, with_frames, &frames);
    ASSERT_EQ(with_frames, deliver(out, uavs, settings, d, &grid));
  }
}

TEST(SpatialGrid, WorldMinimumSeparationEqualsThePairwiseMinimum) {
  hal::Random rng(5);
  auto start = random_swarm(rng, 60, 40, 0);
  double brute = 1e9;
  for (std::size_t i = 0; i < start.size(); ++i) {
    for (std::size_t j = i + 1; j < start.size(); ++j) {
      brute = std::min(brute, (start[i].position - start[j].position).norm());
    }
  }
  config::WorldParams params;
  params.arena_size_m = 40;
  World w(params, 0.1, start, 1);
  EXPECT_EQ(w.stats().min_separation_m, brute);
}

}  // namespace
}  // namespace swarmsweep::world
