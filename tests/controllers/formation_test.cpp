// The SoNS caterpillar formation (SPEC section 6 "SoNS"): 25 nodes, brain + 4 supervisors at 4 m,
// 20 sampling UAVs at 1.5 m; spine S1-S2-brain-S3-S4 along the line; sampling UAVs 1 m apart at
// -9.5 ... +9.5 m from the brain; supervisors above the centres of their groups.
#include "swarmsweep/controllers/formation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

namespace swarmsweep {
namespace {

using controllers::CaterpillarParams;
using controllers::Formation;
using controllers::NodeRole;

// Node numbers of the paper's caterpillar as the library lays it out.
constexpr int kBrain = 0, kS2 = 1, kS1 = 2, kS3 = 3, kS4 = 4;

int count_role(const Formation& f, NodeRole role) {
  int n = 0;
  for (int i = 0; i < f.size(); ++i) n += f.node(i).role == role;
  return n;
}

// Lateral (y) offsets from the brain of every node of `role`, sorted.
std::vector<double> lateral_offsets(const Formation& f, NodeRole role) {
  std::vector<double> out;
  for (int i = 0; i < f.size(); ++i) {
    if (f.node(i).role == role) out.push_back(f.offset_from(0, i).y());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Formation, CaterpillarHasTwentyFiveNodesOneBrainFourSupervisorsTwentySampling) {
  const auto f = Formation::caterpillar(CaterpillarParams{});
  EXPECT_EQ(f.size(), 25);
  EXPECT_EQ(count_role(f, NodeRole::Brain), 1);
  EXPECT_EQ(count_role(f, NodeRole::Supervisor), 4);
  EXPECT_EQ(count_role(f, NodeRole::Sampling), 20);
  EXPECT_EQ(f.node(kBrain).role, NodeRole::Brain);
  EXPECT_EQ(f.node(kBrain).parent, -1);
}

TEST(Formation, SpineIsS1S2BrainS3S4) {
  const auto f = Formation::caterpillar(CaterpillarParams{});
  EXPECT_EQ(f.node(kS2).parent, kBrain);
  EXPECT_EQ(f.node(kS1).parent, kS2);
  EXPECT_EQ(f.node(kS3).parent, kBrain);
  EXPECT_EQ(f.node(kS4).parent, kS3);
  for (int s : {kS2, kS1, kS3, kS4}) EXPECT_EQ(f.node(s).role, NodeRole::Supervisor) << "node " << s;
  // Each spine link is 4 m (4 sampling UAVs x 1 m) along the line, left (+y) then right (-y).
  EXPECT_EQ(f.node(kS2).offset, Eigen::Vector2d(0, 4));
  EXPECT_EQ(f.node(kS1).offset, Eigen::Vector2d(0, 4));
  EXPECT_EQ(f.node(kS3).offset, Eigen::Vector2d(0, -4));
  EXPECT_EQ(f.node(kS4).offset, Eigen::Vector2d(0, -4));
  EXPECT_EQ(f.children(kBrain).size(), 2u + 4u);  // S2, S3 and four sampling UAVs
  EXPECT_EQ(f.depth(kS1), 2);
  EXPECT_EQ(f.depth(kS4), 2);
}

TEST(Formation, FourSamplingLeavesUnderEachSpineNodeInOrderBrainS2S1S3S4) {
  const auto f = Formation::caterpillar(CaterpillarParams{});
  const int spine[] = {kBrain, kS2, kS1, kS3, kS4};
  const double y[] = {-1.5, -0.5, 0.5, 1.5};
  for (int k = 0; k < 5; ++k) {
    for (int j = 0; j < 4; ++j) {
      const int n = 5 + 4 * k + j;
      SCOPED_TRACE(::testing::Message() << "node " << n);
      EXPECT_EQ(f.node(n).parent, spine[k]);
      EXPECT_EQ(f.node(n).role, NodeRole::Sampling);
      EXPECT_EQ(f.node(n).offset, Eigen::Vector2d(0, y[j]));
      EXPECT_TRUE(f.children(n).empty());
      EXPECT_EQ(f.depth(n), f.depth(spine[k]) + 1);
    }
  }
}

TEST(Formation, SamplingUavsAreOneMetreApartFromMinusToPlusNinePointFive) {
  const auto f = Formation::caterpillar(CaterpillarParams{});
  const auto ys = lateral_offsets(f, NodeRole::Sampling);
  ASSERT_EQ(ys.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_DOUBLE_EQ(ys[static_cast<std::size_t>(i)], -9.5 + i) << "sampling #" << i;
  for (int i = 0; i < f.size(); ++i) EXPECT_DOUBLE_EQ(f.offset_from(0, i).x(), 0.0) << "node " << i;  // one line
}

TEST(Formation, SupervisorsAboveTheCentresOfTheirGroups) {
  const auto f = Formation::caterpillar(CaterpillarParams{});
  auto ys = lateral_offsets(f, NodeRole::Supervisor);
  ys.push_back(f.offset_from(0, kBrain).y());
  std::sort(ys.begin(), ys.end());
  EXPECT_EQ(ys, (std::vector<double>{-8, -4, 0, 4, 8}));
  EXPECT_DOUBLE_EQ(f.offset_from(0, kS1).y(), 8);
  EXPECT_DOUBLE_EQ(f.offset_from(0, kS4).y(), -8);
  // Each supervisor's own sampling UAVs are centred on it.
  for (int s : {kBrain, kS2, kS1, kS3, kS4}) {
    double sum = 0;
    for (int c : f.children(s)) {
      if (f.node(c).role == NodeRole::Sampling) sum += f.node(c).offset.y();
    }
    EXPECT_DOUBLE_EQ(sum, 0.0) << "supervisor node " << s;
  }
}

TEST(Formation, AltitudesFourMetresForSupervisorsOnePointFiveForSampling) {
  const auto f = Formation::caterpillar(CaterpillarParams{});
  for (int i = 0; i < f.size(); ++i) {
    EXPECT_DOUBLE_EQ(f.node(i).altitude, f.node(i).role == NodeRole::Sampling ? 1.5 : 4.0) << "node " << i;
  }
}

TEST(Formation, SpacingIsConfigurableTwoMetreCellsGiveTwoMetreSpacing) {
  CaterpillarParams p;
  p.spacing_m = 2.0;
  const auto f = Formation::caterpillar(p);
  const auto ys = lateral_offsets(f, NodeRole::Sampling);
  ASSERT_EQ(ys.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_DOUBLE_EQ(ys[static_cast<std::size_t>(i)], -19.0 + 2 * i) << "sampling #" << i;
  auto sup = lateral_offsets(f, NodeRole::Supervisor);
  sup.push_back(0);
  std::sort(sup.begin(), sup.end());
  EXPECT_EQ(sup, (std::vector<double>{-16, -8, 0, 8, 16}));
  EXPECT_DOUBLE_EQ(f.sampling_width(), 40.0);
  EXPECT_DOUBLE_EQ(f.max_radius(), 19.0);
}

TEST(Formation, SamplingWidthIsTwentyMetres) {
  EXPECT_DOUBLE_EQ(Formation::caterpillar(CaterpillarParams{}).sampling_width(), 20.0);
}

TEST(Formation, MaxRadiusIsTheFarthestSamplingUav) {
  EXPECT_DOUBLE_EQ(Formation::caterpillar(CaterpillarParams{}).max_radius(), 9.5);
}

TEST(Formation, SubtreeListsEveryDescendantShallowestFirst) {
  const auto f = Formation::caterpillar(CaterpillarParams{});
  const auto all = f.subtree(kBrain);
  EXPECT_EQ(all.size(), 24u);
  EXPECT_EQ(std::set<int>(all.begin(), all.end()).size(), 24u);
  for (std::size_t i = 1; i < all.size(); ++i) EXPECT_LE(f.depth(all[i - 1]), f.depth(all[i]));
  // S2's sub-tree: S1 and the 8 sampling UAVs of S2 and S1.
  const auto s2 = f.subtree(kS2);
  EXPECT_EQ(std::set<int>(s2.begin(), s2.end()),
            (std::set<int>{kS1, 9, 10, 11, 12, 13, 14, 15, 16}));
  EXPECT_EQ(s2.size(), 9u);
  EXPECT_TRUE(f.subtree(5).empty());
}

TEST(Formation, OffsetFromAnAncestorSumsTheChain) {
  const auto f = Formation::caterpillar(CaterpillarParams{});
  EXPECT_EQ(f.offset_from(kS2, 16), Eigen::Vector2d(0, 4 + 1.5));  // S1's last sampling UAV seen from S2
  EXPECT_EQ(f.offset_from(kBrain, 16), Eigen::Vector2d(0, 9.5));
  EXPECT_EQ(f.offset_from(kS3, 24), Eigen::Vector2d(0, -4 + 1.5));
  EXPECT_EQ(f.offset_from(7, 7), Eigen::Vector2d(0, 0));
  EXPECT_TRUE(f.is_ancestor(kBrain, 16));
  EXPECT_TRUE(f.is_ancestor(kS2, 16));
  EXPECT_FALSE(f.is_ancestor(kS3, 16));
  EXPECT_FALSE(f.is_ancestor(16, 16));
}

TEST(Formation, OffsetFromANonAncestorThrows) {
  const auto f = Formation::caterpillar(CaterpillarParams{});
  EXPECT_THROW(f.offset_from(kS3, 16), std::invalid_argument);
}

TEST(Formation, RejectsAnEvenSpine) {
  CaterpillarParams p;
  p.supervisors = 4;
  EXPECT_THROW(Formation::caterpillar(p), std::invalid_argument);
}

}  // namespace
}  // namespace swarmsweep
