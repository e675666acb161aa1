#include "swarmsweep/dds/convert.hpp"

#include <gtest/gtest.h>

namespace swarmsweep {
namespace {

protocol::SensorBundle full_bundle() {
  protocol::SensorBundle b;
  b.agent_id = 7;
  b.step = 123456789012LL;
  b.time_s = 12345.6789;
  b.period_s = 0.1;
  b.altitude = 1.4999999999999;
  b.body_velocity = {0.1 + 0.2, -1e-17, 3.0};
  b.yaw = -3.14159;
  b.yaw_rate = 1.5707963267948966;
  b.sender_positions = true;
  b.pheromone = {true, 5000, 1.5, 0.25};
  for (std::size_t i = 0; i < protocol::kMaxEdges; ++i) b.edges.push_back({0.01 * i, 0.6, -0.8});
  for (std::size_t i = 0; i < protocol::kMaxObstacles; ++i) b.obstacles.push_back({1.0 * i, -2.0, 0.1});
  for (std::size_t i = 0; i < protocol::kMaxNeighbours; ++i) {
    b.neighbours.push_back({static_cast<std::int32_t>(i), {1, 2, 3}, 0.5});
  }
  for (std::size_t i = 0; i < protocol::kMaxInbox; ++i) {
    b.inbox.push_back({static_cast<std::int32_t>(i), i % 2 == 0, {4, 5, 6},
                       protocol::RadioPayload(i % (protocol::kRadioPayload + 1), static_cast<std::uint8_t>(i))});
  }
  return b;
}

TEST(Convert, SensorBundleRoundTripsBitForBit) {
  const auto bundle = full_bundle();
  msg::SensorStep wire;
  dds::to_wire(bundle, wire);
  EXPECT_EQ(dds::from_wire(wire), bundle);
}

TEST(Convert, CommandRoundTripsBitForBit) {
  protocol::Command c;
  c.agent_id = 24;
  c.step = 99;
  c.body_vx = 0.1 + 0.2;
  c.body_vy = -0.0;
  c.yaw_rate = 1e-300;
  c.altitude = 1.5;
  c.sampling = true;
  c.parent = 7;
  for (std::size_t i = 0; i < protocol::kMaxOutbox; ++i) {
    c.outbox.push_back({2.5 * i, protocol::RadioPayload(protocol::kRadioPayload - i, 0xAB)});
  }
  msg::CommandStep wire;
  dds::to_wire(c, wire);
  EXPECT_EQ(dds::from_wire(wire), c);
}

TEST(Convert, ABundleOverTheCapIsRefused) {
  auto bundle = full_bundle();
  bundle.obstacles.push_back({});
  msg::SensorStep wire;
  EXPECT_THROW(dds::to_wire(bundle, wire), std::length_error);
}

TEST(Convert, APayloadOverTheCapIsRefused) {
  protocol::Command c;
  c.outbox.push_back({1.0, protocol::RadioPayload(protocol::kRadioPayload + 1, 1)});
  msg::CommandStep wire;
  EXPECT_THROW(dds::to_wire(c, wire), std::length_error);
}

TEST(Convert, ReusedWireSampleCarriesNoStaleEntries) {
  msg::SensorStep wire;
  dds::to_wire(full_bundle(), wire);
  protocol::SensorBundle small;
  small.agent_id = 1;
  small.edges.push_back({0.5, 1, 0});
  dds::to_wire(small, wire);
  EXPECT_EQ(dds::from_wire(wire), small);
}

TEST(Convert, PerceptionOfARealVehicleCarriesTheWholeBundle) {
  // Hardware in the loop: the world's sensing of a real vehicle, on its perception topics.
  const auto b = full_bundle();
  dds::PerceptionSamples samples;
  dds::to_perception(b, 1234.5, samples);
  EXPECT_EQ(samples.boundary.stamp_s(), 1234.5);
  EXPECT_EQ(samples.radio.stamp_s(), 1234.5);
  ASSERT_EQ(samples.boundary.n_edges(), b.edges.size());
  EXPECT_EQ(samples.boundary.edges()[3].distance(), b.edges[3].distance);
  ASSERT_EQ(samples.obstacles.n_obstacles(), b.obstacles.size());
  EXPECT_EQ(samples.obstacles.obstacles()[5].x(), b.obstacles[5].x);
  ASSERT_EQ(samples.neighbours.n_neighbours(), b.neighbours.size());
  EXPECT_EQ(samples.neighbours.neighbours()[7].id(), 7);
  EXPECT_EQ(samples.radio.step(), b.step);
  EXPECT_EQ(dds::inbox_of(samples.radio), b.inbox);
  EXPECT_TRUE(samples.pheromone.available());
  EXPECT_EQ(samples.pheromone.left(), b.pheromone.left);
}

}  // namespace
}  // namespace swarmsweep
