// The real backend's perception and radio over DDS (issue 6, item 4): fresh perception reaches the
// bundle, stale perception counts as nothing seen, and radio broadcasts reach the other agents but
// not the sender. Two participants on a DDS domain of their own (tests run side by side).
#include "perception_link.hpp"
#include "support/test_domain.hpp"
#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace swarmsweep::vehicle {
namespace {

using testing_support::TestDomain;

// Polls until `done` holds or 5 s pass.
template <class F>
bool eventually(F done) {
  for (int i = 0; i < 100; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

TEST(PerceptionLink, FreshPerceptionFillsTheBundleAndStalePerceptionDoesNot) {
  TestDomain domain;
  dds::Participant agent_side(domain.id(), "agent");
  dds::Participant perception_side(domain.id(), "perception");
  PerceptionLink link(agent_side, 4, 8, config::VehicleDevices{}, 0.5);
  auto* writer = perception_side.writer(
      perception_side.topic<msg::BoundaryPerceptionPubSubType>(dds::topics::perception(4, "boundary")), dds::stream_writer_qos());
  msg::BoundaryPerception b;
  b.agent_id(4);
  b.n_edges(1);
  b.edges()[0].distance(0.03);
  b.edges()[0].normal_x(-1);
  protocol::SensorBundle bundle;
  ASSERT_TRUE(eventually([&] {
    b.stamp_s(wall_clock_s());
    writer->write(&b);
    bundle = {};
    link.fill(bundle, wall_clock_s());
    return !bundle.edges.empty();
  })) << "no perception arrived";
  EXPECT_DOUBLE_EQ(bundle.edges[0].distance, 0.03);
  EXPECT_DOUBLE_EQ(bundle.edges[0].normal_x, -1);
  // The same sample a second later is too old: nothing seen.
  protocol::SensorBundle later;
  link.fill(later, wall_clock_s() + 1.0);
  EXPECT_TRUE(later.edges.empty());
  EXPECT_GE(link.stale_samples(), 1u);
}

TEST(PerceptionLink, RadioReachesTheOthersButNotTheSender) {
  TestDomain domain;
  dds::Participant a(domain.id(), "a"), b(domain.id(), "b");
  PerceptionLink sender(a, 1, 8, config::VehicleDevices{}, 0.5);
  PerceptionLink receiver(b, 2, 8, config::VehicleDevices{}, 0.5);
  protocol::SensorBundle got;
  ASSERT_TRUE(eventually([&] {
    sender.broadcast({{10.0, {0x53, 1, 2, 3}}}, wall_clock_s());
    receiver.fill(got, wall_clock_s());
    return !got.inbox.empty();
  })) << "no radio frame arrived";
  EXPECT_EQ(got.inbox[0].sender, 1);
  EXPECT_EQ(got.inbox[0].payload, (protocol::RadioPayload{0x53, 1, 2, 3}));
  EXPECT_FALSE(got.inbox[0].has_position);  // a real radio says nothing of where the sender is
  protocol::SensorBundle own;
  sender.fill(own, wall_clock_s());
  EXPECT_TRUE(own.inbox.empty()) << "an agent heard its own broadcast";
}

// Agent 3 publishing on its own radio topic a frame that claims to come from agent 7 is dropped;
// its honest frame on the same topic gets through (DDS permissions cover the topic, not the payload).
TEST(PerceptionLink, AFrameClaimingAnotherSenderThanItsTopicIsDropped) {
  TestDomain domain;
  dds::Participant a(domain.id(), "a"), b(domain.id(), "b");
  PerceptionLink receiver(b, 2, 8, config::VehicleDevices{}, 0.5);
  auto* writer = a.writer(a.topic<msg::RadioFramePubSubType>(dds::topics::radio(3)), dds::stream_writer_qos());
  msg::RadioFrame forged;
  forged.sender(7);
  forged.length(1);
  msg::RadioFrame honest = forged;
  honest.sender(3);
  protocol::SensorBundle got;
  ASSERT_TRUE(eventually([&] {
    writer->write(&forged);
    writer->write(&honest);
    receiver.fill(got, wall_clock_s());
    return !got.inbox.empty();
  })) << "no radio frame arrived";
  for (const auto& m : got.inbox) EXPECT_EQ(m.sender, 3) << "a forged sender got through";
}

TEST(PerceptionLink, ADeviceSetToNoneIsNeverFilled) {
  TestDomain domain;
  dds::Participant agent_side(domain.id(), "agent"), perception_side(domain.id(), "perception");
  config::VehicleDevices devices;
  devices.boundary_camera = "none";
  PerceptionLink link(agent_side, 5, 8, devices, 0.5);
  PerceptionLink control(agent_side, 5, 8, config::VehicleDevices{}, 0.5);  // proves the samples flow
  auto* writer = perception_side.writer(
      perception_side.topic<msg::BoundaryPerceptionPubSubType>(dds::topics::perception(5, "boundary")), dds::stream_writer_qos());
  msg::BoundaryPerception b;
  b.n_edges(1);
  for (int i = 0; i < 20; ++i) {
    b.stamp_s(wall_clock_s());
    writer->write(&b);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  protocol::SensorBundle bundle, seen;
  link.fill(bundle, wall_clock_s());
  control.fill(seen, wall_clock_s());
  EXPECT_TRUE(bundle.edges.empty());
  EXPECT_EQ(seen.edges.size(), 1u);
}

}  // namespace
}  // namespace swarmsweep::vehicle
