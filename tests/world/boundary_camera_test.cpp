// detect_boundaries: the downward camera's square footprint (half-width altitude * tan(fov/2),
// aligned with the body axes) reports each arena edge inside it in the body frame.
#include "world/test_util.hpp"
#include "swarmsweep/world/sensors.hpp"

#include <gtest/gtest.h>

namespace swarmsweep::world {
namespace {

using test::uav_at;

const Arena kArena = Arena::square(40);  // x, y in [-20, 20]

TEST(BoundaryCamera, WellInsideSeesNothing) {
  EXPECT_TRUE(detect_boundaries(kArena, uav_at(0, 0, 1.5), 90).empty());
}

TEST(BoundaryCamera, NearOneEdgeSeesOnlyThatEdge) {
  EXPECT_EQ(detect_boundaries(kArena, uav_at(0, -19, 1.5), 90).size(), 1u);
}

TEST(BoundaryCamera, EdgeDistanceIsTheSignedPerpendicularDistance) {
  const auto edges = detect_boundaries(kArena, uav_at(3, -19, 1.5, 90), 90);
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_NEAR(edges[0].distance, 1.0, 1e-12);
}

TEST(BoundaryCamera, InwardNormalIsInTheBodyFrame) {
  // Heading north (yaw 90 deg) near the south edge: the interior (+y world) is straight ahead.
  const auto edges = detect_boundaries(kArena, uav_at(0, -19, 1.5, 90), 90);
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_NEAR(edges[0].normal_x, 1.0, 1e-12);
  EXPECT_NEAR(edges[0].normal_y, 0.0, 1e-12);
}

TEST(BoundaryCamera, EastEdgeNormalPointsLeftWhenHeadingNorth) {
  // Inward normal (-1, 0) world; heading north, -x world is the body's left (+y body).
  const auto edges = detect_boundaries(kArena, uav_at(19, 0, 1.5, 90), 90);
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_NEAR(edges[0].normal_x, 0.0, 1e-12);
  EXPECT_NEAR(edges[0].normal_y, 1.0, 1e-12);
}

TEST(BoundaryCamera, NearACornerSeesTwoEdges) {
  const auto edges = detect_boundaries(kArena, uav_at(19, 19, 1.5), 90);
  ASSERT_EQ(edges.size(), 2u);
  // East edge: distance 1, normal (-1, 0); north edge: distance 1, normal (0, -1) (yaw 0).
  EXPECT_NEAR(edges[0].distance, 1.0, 1e-12);
  EXPECT_NEAR(edges[1].distance, 1.0, 1e-12);
  EXPECT_NEAR(edges[0].normal_x + edges[1].normal_x, -1.0, 1e-12);
  EXPECT_NEAR(edges[0].normal_y + edges[1].normal_y, -1.0, 1e-12);
}

TEST(BoundaryCamera, OutsideTheArenaDistanceIsNegative) {
  const auto edges = detect_boundaries(kArena, uav_at(0, -20.5, 1.5), 90);
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_NEAR(edges[0].distance, -0.5, 1e-12);
}

TEST(BoundaryCamera, HalfWidthEqualsAltitudeWithNinetyDegreeFov) {
  EXPECT_EQ(detect_boundaries(kArena, uav_at(0, -18.6, 1.5), 90).size(), 1u);  // 1.4 m < 1.5 m
}

TEST(BoundaryCamera, EdgeBeyondHalfWidthIsNotSeen) {
  EXPECT_TRUE(detect_boundaries(kArena, uav_at(0, -18.4, 1.5), 90).empty());  // 1.6 m > 1.5 m
}

TEST(BoundaryCamera, FootprintGrowsWithAltitude) {
  EXPECT_EQ(detect_boundaries(kArena, uav_at(0, -17.1, 3.0), 90).size(), 1u);  // 2.9 m < 3 m
}

TEST(BoundaryCamera, NarrowerFovShrinksTheFootprint) {
  // fov 60: half-width = 1.5 * tan(30 deg) = 0.866 m; an edge 0.95 m away is outside it.
  EXPECT_TRUE(detect_boundaries(kArena, uav_at(0, -19.05, 1.5), 60).empty());
}

TEST(BoundaryCamera, FootprintIsASquareAlignedWithTheBodyAxes) {
  // Yaw 45 deg: the footprint's corner reaches 1.5 * sqrt(2) = 2.12 m towards the south edge,
  // which is 2 m away; with yaw 0 the same edge is beyond the 1.5 m half-width.
  ASSERT_TRUE(detect_boundaries(kArena, uav_at(0, -18, 1.5, 0), 90).empty());
  EXPECT_EQ(detect_boundaries(kArena, uav_at(0, -18, 1.5, 45), 90).size(), 1u);
}

}  // namespace
}  // namespace swarmsweep::world
