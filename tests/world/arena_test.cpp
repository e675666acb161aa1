#include "swarmsweep/world/arena.hpp"
#include "swarmsweep/world/coverage_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace swarmsweep::world {
namespace {

// contains() as its definition says: on the arena side of every edge's line.
bool inside_by_edges(const Arena& arena, const Eigen::Vector2d& p) {
  for (const auto& e : arena.edges()) {
    if (e.signed_distance(p) < 0) return false;
  }
  return true;
}

void expect_contains_agrees(const Arena& arena, double half) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5 * half, 1.5 * half);
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d p(u(rng), u(rng));
    ASSERT_EQ(arena.contains(p), inside_by_edges(arena, p)) << p.transpose();
  }
  // On the edges and the vertices themselves, and a hair either side of them.
  for (const auto& v : arena.vertices()) {
    for (const double dx : {-1e-12, 0.0, 1e-12}) {
      for (const double dy : {-1e-12, 0.0, 1e-12}) {
        const Eigen::Vector2d p = v + Eigen::Vector2d(dx, dy);
        ASSERT_EQ(arena.contains(p), inside_by_edges(arena, p)) << p.transpose();
      }
    }
  }
}

TEST(Arena, SquareContainsExactlyWhereEveryEdgeSaysInside) {
  const auto arena = Arena::square(40);
  expect_contains_agrees(arena, 20);
  EXPECT_TRUE(arena.contains({20, 20}));  // a corner is inside (distance 0)
  EXPECT_FALSE(arena.contains({20, std::nextafter(20.0, 21.0)}));
}

TEST(Arena, RectangleWithAnOddOriginAgreesToo) {
  const Arena arena({{-3.3, 1.1}, {7.7, 1.1}, {7.7, 9.9}, {-3.3, 9.9}});
  expect_contains_agrees(arena, 12);
}

TEST(Arena, TiltedPolygonAgrees) {
  std::vector<Eigen::Vector2d> v;
  for (int k = 0; k < 6; ++k) v.emplace_back(10 * std::cos(0.3 + k * M_PI / 3), 10 * std::sin(0.3 + k * M_PI / 3));
  const Arena arena(v);
  expect_contains_agrees(arena, 10);
  EXPECT_TRUE(arena.contains({0, 0}));
  EXPECT_FALSE(arena.contains({10, 10}));
}

TEST(FloorToInt, EqualsTheFloorOfLibm) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int k = 0; k < 100000; ++k) {
    const double v = u(rng) / (1 + k % 1000);
    ASSERT_EQ(floor_to_int(v), static_cast<int>(std::floor(v))) << v;
  }
  for (const double v : {-2.0, -1.0, -0.5, -0.0, 0.0, 0.5, 1.0, 2.0, -1e-300, 1e-300, std::nextafter(-1.0, 0.0),
                         std::nextafter(1.0, 0.0), std::nextafter(-1.0, -2.0)}) {
    EXPECT_EQ(floor_to_int(v), static_cast<int>(std::floor(v))) << v;
  }
}

}  // namespace
}  // namespace swarmsweep::world
