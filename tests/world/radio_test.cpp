// deliver(): per-message range capped at max_range_m (3-D), live UAVs only, deterministic order,
// optional loss and sender positions.
#include "world/test_util.hpp"
#include "swarmsweep/world/radio_medium.hpp"

#include <gtest/gtest.h>

namespace swarmsweep::world {
namespace {

using protocol::Broadcast;
using test::uav_at;
using Outboxes = std::vector<std::vector<Broadcast>>;

Broadcast message(double range, std::uint8_t tag) { return {range, {tag}}; }

std::vector<std::vector<protocol::ReceivedMessage>> send(const Outboxes& out, const std::vector<UavState>& uavs,
                                                         RadioSettings settings = {}, std::uint64_t seed = 1) {
  hal::Random rng(seed);
  return deliver(out, uavs, settings, rng);
}

TEST(Radio, MessageRangeLimitsDelivery) {
  // Range 5 m: the UAV 4 m away hears it, the one 6 m away does not.
  const auto in = send({{message(5, 1)}, {}, {}}, {uav_at(0, 0, 1.5), uav_at(4, 0, 1.5), uav_at(-6, 0, 1.5)});
  EXPECT_EQ(in[1].size(), 1u);
  EXPECT_TRUE(in[2].empty());
}

TEST(Radio, MessageRangeIsCappedAtMaxRange) {
  // Asked for 50 m, capped at 10 m: 9.5 m heard, 10.5 m not.
  const auto in = send({{message(50, 1)}, {}, {}}, {uav_at(0, 0, 1.5), uav_at(9.5, 0, 1.5), uav_at(0, 10.5, 1.5)});
  EXPECT_EQ(in[1].size(), 1u);
  EXPECT_TRUE(in[2].empty());
}

TEST(Radio, RangeIsThreeDimensional) {
  // 4 m horizontally, 4 m up: 5.66 m > 5 m.
  const auto in = send({{message(5, 1)}, {}}, {uav_at(0, 0, 1.5), uav_at(4, 0, 5.5)});
  EXPECT_TRUE(in[1].empty());
}

TEST(Radio, SenderDoesNotHearItself) {
  const auto in = send({{message(10, 1)}, {}}, {uav_at(0, 0, 1.5), uav_at(1, 0, 1.5)});
  EXPECT_TRUE(in[0].empty());
}

TEST(Radio, MessageCarriesSenderIdAndPayload) {
  const auto in = send({{}, {message(10, 7)}}, {uav_at(0, 0, 1.5), uav_at(1, 0, 1.5)});
  ASSERT_EQ(in[0].size(), 1u);
  EXPECT_EQ(in[0][0].sender, 1);
  EXPECT_EQ(in[0][0].payload, protocol::RadioPayload{7});
}

TEST(Radio, DeadSenderIsSilent) {
  const auto in = send({{message(10, 1)}, {}}, {uav_at(0, 0, 1.5, 0, false), uav_at(1, 0, 1.5)});
  EXPECT_TRUE(in[1].empty());
}

TEST(Radio, DeadReceiverHearsNothing) {
  const auto in = send({{message(10, 1)}, {}}, {uav_at(0, 0, 1.5), uav_at(1, 0, 1.5, 0, false)});
  EXPECT_TRUE(in[1].empty());
}

TEST(Radio, OrderIsSenderIdThenMessageOrder) {
  const Outboxes out{{message(10, 1), message(10, 2)}, {message(10, 3)}, {message(10, 4), message(10, 5)}, {}};
  const auto in = send(out, {uav_at(0, 0, 1.5), uav_at(1, 0, 1.5), uav_at(2, 0, 1.5), uav_at(3, 0, 1.5)});
  ASSERT_EQ(in[3].size(), 5u);
  for (std::uint8_t k = 0; k < 5; ++k) EXPECT_EQ(in[3][k].payload[0], k + 1) << int(k);
}

TEST(Radio, LossProbabilityOneDeliversNothing) {
  RadioSettings s;
  s.loss_probability = 1.0;
  const auto in = send({{message(10, 1), message(10, 2)}, {}, {}}, {uav_at(0, 0, 1.5), uav_at(1, 0, 1.5), uav_at(2, 0, 1.5)}, s);
  EXPECT_TRUE(in[1].empty() && in[2].empty());
}

TEST(Radio, LossProbabilityPointThreeDeliversAboutSeventyPercent) {
  // 20000 single deliveries: SD of the fraction = sqrt(0.3 * 0.7 / 20000) = 0.0032; +-0.015 is 4.6 SD.
  RadioSettings s;
  s.loss_probability = 0.3;
  hal::Random rng(11);
  const std::vector<UavState> uavs{uav_at(0, 0, 1.5), uav_at(1, 0, 1.5)};
  int delivered = 0;
  constexpr int kTrials = 20000;
  for (int i = 0; i < kTrials; ++i) delivered += static_cast<int>(deliver({{message(10, 1)}, {}}, uavs, s, rng)[1].size());
  EXPECT_NEAR(static_cast<double>(delivered) / kTrials, 0.7, 0.015);
}

TEST(Radio, SameSeedGivesSameDeliveries) {
  RadioSettings s;
  s.loss_probability = 0.5;
  std::vector<UavState> uavs;
  Outboxes out;
  for (int i = 0; i < 8; ++i) {
    uavs.push_back(uav_at(i, 0, 1.5));
    out.push_back({message(10, static_cast<std::uint8_t>(i)), message(10, static_cast<std::uint8_t>(i + 100))});
  }
  EXPECT_EQ(send(out, uavs, s, 99), send(out, uavs, s, 99));
}

TEST(Radio, SenderPositionIsInTheReceiversBodyFrame) {
  // Receiver 0 heads north; sender 1 is 3 m north, 0.5 m higher: straight ahead.
  RadioSettings s;
  s.sender_position = true;
  const auto in = send({{}, {message(10, 1)}}, {uav_at(0, 0, 1.5, 90), uav_at(0, 3, 2.0)}, s);
  ASSERT_EQ(in[0].size(), 1u);
  ASSERT_TRUE(in[0][0].has_position);
  EXPECT_NEAR(in[0][0].position.x, 3.0, 1e-12);
  EXPECT_NEAR(in[0][0].position.y, 0.0, 1e-12);
  EXPECT_NEAR(in[0][0].position.z, 0.5, 1e-12);
}

TEST(Radio, NoSenderPositionUnlessGranted) {
  const auto in = send({{}, {message(10, 1)}}, {uav_at(0, 0, 1.5), uav_at(1, 0, 1.5)});
  ASSERT_EQ(in[0].size(), 1u);
  EXPECT_FALSE(in[0][0].has_position);
}

TEST(Radio, WorldDeliversAtTheNextStep) {
  // A broadcast commanded at step k is in the receiver's bundle for step k+1.
  config::WorldParams p;
  World w(p, 0.1, {uav_at(0, 0, 1.5), uav_at(2, 0, 1.5)}, 1);
  auto c = test::command(0, 1.5, false);
  c.outbox = {message(10, 42)};
  const auto idle = test::command(0, 1.5, false);
  w.advance({&c, &idle});
  ASSERT_EQ(w.bundle(1).inbox.size(), 1u);
  EXPECT_EQ(w.bundle(1).inbox[0].payload, protocol::RadioPayload{42});
}

}  // namespace
}  // namespace swarmsweep::world
