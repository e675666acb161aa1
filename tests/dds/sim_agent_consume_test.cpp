// SimRobot::consume and SimAgent::step_consuming (the in-process runner's path): taking the inbox's
// payloads from the bundle gives the controller exactly what copying them gives, step after step,
// while the bundle's storage goes round between the world and the robot.
#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/sim/sim_agent.hpp"
#include "swarmsweep/world/coverage_run.hpp"

#include <spdlog/sinks/null_sink.h>

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace swarmsweep {
namespace {

std::shared_ptr<spdlog::logger> quiet() {
  return std::make_shared<spdlog::logger>("consume", std::make_shared<spdlog::sinks::null_sink_mt>());
}

void expect_same_inbox(const hal::Radio& a, const hal::Radio& b) {
  ASSERT_EQ(a.received().size(), b.received().size());
  for (std::size_t i = 0; i < a.received().size(); ++i) {
    EXPECT_EQ(a.received()[i].sender, b.received()[i].sender);
    EXPECT_EQ(a.received()[i].payload, b.received()[i].payload);
    EXPECT_EQ(a.received()[i].sender_position, b.received()[i].sender_position);
  }
}

TEST(SimRobotConsume, ShowsTheInboxAsLoadDoesStepAfterStep) {
  sim::DeviceSet devices;
  sim::SimRobot copying(3, 1, quiet(), devices), taking(3, 1, quiet(), devices);
  protocol::SensorBundle bundle;
  bundle.period_s = 0.1;
  bundle.sender_positions = true;
  // Steps with inboxes that grow, shrink and change their payloads' lengths, refilled in place as
  // the world refills a consumed bundle (its messages then hold the robot's older payloads).
  const std::vector<std::vector<std::vector<std::uint8_t>>> steps = {
      {{1, 2, 3}, {9}, {}}, {{5, 5, 5, 5, 5}, {6}}, {{7}, {8, 8}, {9, 9, 9}, {10}}, {}, {{11, 12}}};
  for (std::size_t k = 0; k < steps.size(); ++k) {
    bundle.step = static_cast<std::int64_t>(k);
    bundle.inbox.resize(steps[k].size());
    for (std::size_t i = 0; i < steps[k].size(); ++i) {
      auto& m = bundle.inbox[i];
      m.sender = static_cast<std::int32_t>(10 * k + i);
      m.payload.assign(steps[k][i].begin(), steps[k][i].end());
      m.has_position = i % 2 == 0;
      m.position = {0.5 * static_cast<double>(i), 1.0, 2.0};
    }
    copying.load(bundle);
    taking.consume(bundle);
    ASSERT_NE(copying.radio(), nullptr);
    expect_same_inbox(*copying.radio(), *taking.radio());
    ASSERT_EQ(taking.radio()->received().size(), steps[k].size());
    for (std::size_t i = 0; i < steps[k].size(); ++i) EXPECT_EQ(taking.radio()->received()[i].payload, steps[k][i]);
  }
}

// Two swarms of SimAgents over two worlds with the same seed: one copies its bundles, the other
// consumes them. Their commands stay equal, step for step.
TEST(SimAgentConsume, CommandsEqualTheCopyingPathOverAThousandSteps) {
  for (const char* approach : {"sons-rw", "ldr-random", "ldr-repulsive"}) {
    SCOPED_TRACE(approach);
    config::Scenario s;
    s.approach = approach;
    s.seed = 3;
    // Set up as run_inprocess sets up its world.
    const auto params = config::resolved_world(s);
    sim::SimCapabilities capabilities;
    capabilities.sender_positions = params.radio_sender_position.value_or(false);
    capabilities.pheromones = params.pheromone_enabled.value_or(false);
    const auto asked = sim::check_devices(s.approach, s.controllers, capabilities);
    world::CoverageRun copied(s), consumed(s);
    copied.world().set_relative_positioning(asked.relative_positioning);
    consumed.world().set_relative_positioning(asked.relative_positioning);
    std::vector<std::unique_ptr<sim::SimAgent>> a, b;
    for (int id = 0; id < s.agents; ++id) {
      a.push_back(std::make_unique<sim::SimAgent>(id, s.approach, s.controllers, s.seed, quiet()));
      b.push_back(std::make_unique<sim::SimAgent>(id, s.approach, s.controllers, s.seed, quiet()));
    }
    std::vector<protocol::Command> ca(a.size()), cb(b.size());
    std::vector<const protocol::Command*> pa(a.size()), pb(b.size());
    std::size_t messages = 0;
    for (int step = 0; step < 1000 && !copied.finished(); ++step) {
      for (std::size_t i = 0; i < a.size(); ++i) {
        messages += copied.world().bundle(i).inbox.size();
        a[i]->step(copied.world().bundle(i), ca[i]);
        b[i]->step_consuming(consumed.world().bundle_to_consume(i), cb[i]);
        ASSERT_EQ(ca[i], cb[i]) << "agent " << i << " at step " << step;
        pa[i] = &ca[i];
        pb[i] = &cb[i];
      }
      copied.advance(pa);
      consumed.advance(pb);
    }
    EXPECT_GT(messages, 1000u) << "the radio carried too little to tell";
  }
}

}  // namespace
}  // namespace swarmsweep
