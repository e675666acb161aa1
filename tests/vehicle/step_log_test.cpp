// The step log's JSON form of bundles and commands: exact round trips, non-finite values included.
#include "step_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace swarmsweep::protocol {
namespace {

TEST(StepLog, BundlesAndCommandsRoundTripExactly) {
  SensorBundle b;
  b.agent_id = 3;
  b.step = 42;
  b.time_s = 4.2;
  b.period_s = 0.1;
  b.altitude = 1.4999999999999998;
  b.body_velocity = {1.0 / 3, -2e-17, 0.25};
  b.yaw = -3.141592653589793;
  b.edges.push_back({0.03, -1, 1e-300});
  b.obstacles.push_back({1, 2, 3});
  b.neighbours.push_back({7, {4, 5, 6}, 0.5});
  b.inbox.push_back({9, false, {}, {0x53, 0, 255}});
  const auto back = nlohmann::json(b).get<SensorBundle>();
  EXPECT_EQ(back, b);

  Command c;
  c.agent_id = 3;
  c.step = 42;
  c.body_vx = 0.1 + 0.2;
  c.yaw_rate = std::numeric_limits<double>::quiet_NaN();
  c.altitude = std::numeric_limits<double>::infinity();
  c.body_vy = -std::numeric_limits<double>::infinity();
  c.outbox.push_back({10, {1, 2, 3}});
  const auto text = nlohmann::json(c).dump();
  const auto d = nlohmann::json::parse(text).get<Command>();
  EXPECT_EQ(d.body_vx, c.body_vx);
  EXPECT_TRUE(std::isnan(d.yaw_rate));
  EXPECT_EQ(d.altitude, c.altitude);
  EXPECT_EQ(d.body_vy, c.body_vy);
  EXPECT_EQ(d.outbox, c.outbox);
  EXPECT_EQ(nlohmann::json(d), nlohmann::json(c));  // how agent_replay compares
}

}  // namespace
}  // namespace swarmsweep::protocol
