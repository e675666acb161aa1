#include "swarmsweep/protocol/step_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace swarmsweep::protocol {
namespace {

SensorBundle fullest_bundle() {
  SensorBundle b;
  b.agent_id = 24;
  b.step = 9876543210LL;
  b.time_s = 987.6;
  b.period_s = 0.1;
  b.altitude = 1.4999999999999;
  b.body_velocity = {0.1 + 0.2, -0.0, std::numeric_limits<double>::denorm_min()};
  b.yaw = -3.14159;
  b.yaw_rate = std::nextafter(1.0, 2.0);
  b.sender_positions = true;
  b.pheromone = {true, 5000, 1.5, 0.25};
  for (std::size_t i = 0; i < kMaxEdges; ++i) b.edges.push_back({0.01 * i, 0.6, -0.8});
  for (std::size_t i = 0; i < kMaxObstacles; ++i) b.obstacles.push_back({1.0 * i, -2.0, 0.1});
  for (std::size_t i = 0; i < kMaxNeighbours; ++i) b.neighbours.push_back({static_cast<std::int32_t>(i), {1, 2, 3}, 0.5});
  for (std::size_t i = 0; i < kMaxInbox; ++i) {
    b.inbox.push_back({static_cast<std::int32_t>(i), i % 2 == 0, {4, 5, 6}, RadioPayload(kRadioPayload, static_cast<std::uint8_t>(i))});
  }
  return b;
}

Command full_command() {
  Command c;
  c.agent_id = 3;
  c.step = 42;
  c.body_vx = 1.0 / 3.0;
  c.body_vy = -2.5;
  c.yaw_rate = 0.7;
  c.altitude = 1.5;
  c.sampling = true;
  c.parent = 11;
  for (std::size_t i = 0; i < kMaxOutbox; ++i) c.outbox.push_back({3.0 + i, RadioPayload(i * 12, 0xA5)});
  return c;
}

TEST(StepCodec, TheFullestBundleRoundTripsBitForBit) {
  const auto bundle = fullest_bundle();
  std::vector<std::uint8_t> bytes;
  encode_sensors(bundle, bytes);
  EXPECT_EQ(kind_of(bytes.data(), bytes.size()), StepMessage::Sensors);
  EXPECT_LE(bytes.size(), max_step_message_bytes());
  SensorBundle back;
  decode_sensors(bytes.data(), bytes.size(), back);
  EXPECT_EQ(back, bundle);
  EXPECT_TRUE(std::signbit(back.body_velocity.y));  // -0.0 stays -0.0
}

TEST(StepCodec, NaNsKeepTheirBits) {
  SensorBundle bundle;
  bundle.altitude = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::uint8_t> bytes, again;
  encode_sensors(bundle, bytes);
  SensorBundle back;
  decode_sensors(bytes.data(), bytes.size(), back);
  EXPECT_TRUE(std::isnan(back.altitude));
  encode_sensors(back, again);
  EXPECT_EQ(again, bytes);
}

TEST(StepCodec, AnEmptyBundleRoundTripsAndReusesTheTarget) {
  std::vector<std::uint8_t> bytes;
  encode_sensors(fullest_bundle(), bytes);
  SensorBundle target;
  decode_sensors(bytes.data(), bytes.size(), target);
  const SensorBundle empty;
  encode_sensors(empty, bytes);
  decode_sensors(bytes.data(), bytes.size(), target);  // the earlier contents must all be replaced
  EXPECT_EQ(target, empty);
}

TEST(StepCodec, CommandsRoundTrip) {
  const auto command = full_command();
  std::vector<std::uint8_t> bytes;
  encode_answer(command, bytes);
  Command back;
  decode_answer(bytes.data(), bytes.size(), back);
  EXPECT_EQ(back, command);
  EXPECT_LE(bytes.size(), max_step_message_bytes());
}

TEST(StepCodec, HelloAndEndOfRun) {
  std::vector<std::uint8_t> bytes;
  encode_hello(17, bytes);
  EXPECT_EQ(decode_hello(bytes.data(), bytes.size()), 17);
  encode_end_of_run(bytes);
  EXPECT_EQ(kind_of(bytes.data(), bytes.size()), StepMessage::EndOfRun);
}

TEST(StepCodec, EveryTruncationIsRejected) {
  std::vector<std::uint8_t> bytes;
  encode_sensors(fullest_bundle(), bytes);
  SensorBundle b;
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    EXPECT_THROW(decode_sensors(bytes.data(), n, b), MalformedStep) << n << " of " << bytes.size() << " bytes";
  }
  encode_answer(full_command(), bytes);
  Command c;
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_THROW(decode_answer(bytes.data(), n, c), MalformedStep) << n << " of " << bytes.size() << " bytes";
  }
}

TEST(StepCodec, TrailingBytesAnotherKindAndUnknownKindsAreRejected) {
  std::vector<std::uint8_t> bytes;
  encode_answer(full_command(), bytes);
  bytes.push_back(0);
  Command c;
  EXPECT_THROW(decode_answer(bytes.data(), bytes.size(), c), MalformedStep);
  SensorBundle b;
  encode_answer(full_command(), bytes);
  EXPECT_THROW(decode_sensors(bytes.data(), bytes.size(), b), MalformedStep);
  bytes[0] = 99;
  EXPECT_THROW(kind_of(bytes.data(), bytes.size()), MalformedStep);
}

TEST(StepCodec, CountsOverTheCapsAreRejectedBothWays) {
  auto bundle = fullest_bundle();
  bundle.edges.push_back({});
  std::vector<std::uint8_t> bytes;
  EXPECT_THROW(encode_sensors(bundle, bytes), std::length_error);
  auto command = full_command();
  command.outbox[0].payload.assign(kRadioPayload + 1, 0);
  EXPECT_THROW(encode_answer(command, bytes), std::length_error);
  // A peer that claims more edges than the cap: the count sits right after the fixed header.
  encode_sensors(SensorBundle{}, bytes);
  const std::size_t edge_count_at = 1 + 4 + 8 + 3 * 8 + 3 * 8 + 2 * 8;
  bytes[edge_count_at] = static_cast<std::uint8_t>(kMaxEdges + 1);
  SensorBundle b;
  EXPECT_THROW(decode_sensors(bytes.data(), bytes.size(), b), MalformedStep);
}

}  // namespace
}  // namespace swarmsweep::protocol
