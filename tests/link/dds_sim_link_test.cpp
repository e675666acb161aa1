// The agent's end of the lockstep against a scripted world on a DDS domain of its own: a normal
// end, a world that disappears mid-run, and a join that discovery matched one way only; and the
// same agent with the world's local link.
#include "backends/dds/dds_sim_link.hpp"
#include "local_link_server.hpp"
#include "support/test_domain.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <chrono>
#include <future>
#include <memory>
#include <thread>

namespace swarmsweep::agent {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using testing_support::TestDomain;
constexpr int kId = 3;

std::shared_ptr<spdlog::logger> quiet_log() {
  return std::make_shared<spdlog::logger>("link-test", std::make_shared<spdlog::sinks::null_sink_mt>());
}

// The world's endpoints for agent kId; the sensor writer only when asked.
struct ScriptedWorld {
  explicit ScriptedWorld(int domain, bool with_sensor_writer = true) : participant(domain, "scripted-world") {
    status = participant.reader(participant.topic<msg::AgentStatusPubSubType>(dds::topics::agent_status(kId)),
                                dds::state_reader_qos(8));
    commands = participant.reader(participant.topic<msg::CommandStepPubSubType>(dds::topics::commands(kId)),
                                  dds::lockstep_reader_qos(1));
    if (with_sensor_writer) add_sensor_writer();
  }
  void add_sensor_writer() {
    sensors = participant.writer(participant.topic<msg::SensorStepPubSubType>(dds::topics::sensors(kId)),
                                 dds::lockstep_writer_qos());
  }
  // Sends the step until the agent answers it (best effort), for up to 10 s.
  bool step(std::int64_t k) {
    msg::SensorStep s;
    s.agent_id(kId);
    s.step(k);
    msg::CommandStep answer;
    fdds::SampleInfo info;
    for (int i = 0; i < 200; ++i) {
      sensors->write(&s);
      if (commands->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 50'000'000))) {
        while (commands->take_next_sample(&answer, &info) == ReturnCode_t::RETCODE_OK) {
          if (info.valid_data && answer.step() == k) return true;
        }
      }
    }
    return false;
  }
  void end(std::int64_t at_step = 0) {  // the world's step when its run ended
    msg::SensorStep s;
    s.agent_id(kId);
    s.step(at_step);
    s.end_of_run(true);
    for (int i = 0; i < 3; ++i) sensors->write(&s);
  }
  // Sends the step a few times without waiting for an answer.
  void send(std::int64_t k) {
    msg::SensorStep s;
    s.agent_id(kId);
    s.step(k);
    for (int i = 0; i < 10; ++i) {
      sensors->write(&s);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // Distinct agent participants whose status writer this world has matched so far.
  int status_writers_seen() {
    fdds::SubscriptionMatchedStatus st;
    status->get_subscription_matched_status(st);
    return st.total_count;
  }
  bool sensors_matched() {
    fdds::PublicationMatchedStatus st;
    sensors->get_publication_matched_status(st);
    return st.current_count > 0;
  }

  dds::Participant participant;
  fdds::DataReader* status = nullptr;
  fdds::DataReader* commands = nullptr;
  fdds::DataWriter* sensors = nullptr;
};

template <class F>
bool eventually(F done, double within_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(within_s);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

SimLinkOptions options_on(int domain) {
  SimLinkOptions o;
  o.id = kId;
  o.domain = domain;
  o.approach = "rb";
  o.wait_world_s = 30;
  o.world_silent_s = 30;
  return o;
}

protocol::Command answer_with_its_step(const protocol::SensorBundle& b) {
  protocol::Command c;
  c.agent_id = b.agent_id;
  c.step = b.step;
  return c;
}

struct RunningLink {
  RunningLink(const SimLinkOptions& o)
      : link(o, answer_with_its_step, quiet_log()),
        outcome(std::async(std::launch::async, [this] { return link.run(stop); })) {}
  ~RunningLink() {
    stop = true;
    if (outcome.valid()) outcome.wait();
  }
  DdsSimLink link;
  std::atomic<bool> stop{false};
  std::future<LinkOutcome> outcome;
};

bool ready_within(std::future<LinkOutcome>& f, double s) {
  return f.wait_for(std::chrono::duration<double>(s)) == std::future_status::ready;
}

TEST(DdsSimLink, AnswersStepsAndFinishesAtTheEndOfTheRun) {
  TestDomain domain;
  ScriptedWorld world(domain.id());
  RunningLink agent(options_on(domain.id()));
  ASSERT_TRUE(eventually([&] { return world.sensors_matched(); }, 10));
  ASSERT_TRUE(world.step(0));
  ASSERT_TRUE(world.step(1));
  world.end();
  ASSERT_TRUE(ready_within(agent.outcome, 10));
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::Finished);
  EXPECT_EQ(agent.link.steps_done(), 2);
}

TEST(DdsSimLink, AWorldThatDisappearsMidRunIsLostAtOnceNotAfterTheSilenceTimeout) {
  TestDomain domain;
  auto world = std::make_unique<ScriptedWorld>(domain.id());
  RunningLink agent(options_on(domain.id()));
  ASSERT_TRUE(eventually([&] { return world->sensors_matched(); }, 10));
  ASSERT_TRUE(world->step(0));
  world.reset();  // gone without an end of run; a killed world is dropped after its lease
  ASSERT_TRUE(ready_within(agent.outcome, 10)) << "the agent waited for its 30 s silence timeout";
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::WorldLost);
}

TEST(DdsSimLink, JoinsAgainWhenTheWorldReadsItButItsStepsNeverArrive) {
  TestDomain domain;
  ScriptedWorld world(domain.id(), /*with_sensor_writer=*/false);
  auto o = options_on(domain.id());
  o.rejoin_after_s = 1;
  RunningLink agent(o);
  ASSERT_TRUE(eventually([&] { return world.status_writers_seen() >= 1; }, 10));
  // Its status is read but no step comes: after 1 s it joins again with a new participant.
  EXPECT_TRUE(eventually([&] { return world.status_writers_seen() >= 2; }, 10));
  world.add_sensor_writer();
  ASSERT_TRUE(eventually([&] { return world.sensors_matched(); }, 10));
  ASSERT_TRUE(world.step(0));
  world.end();
  ASSERT_TRUE(ready_within(agent.outcome, 10));
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::Finished);
}

TEST(DdsSimLink, JoinsAgainWhileNoWorldIsThereAndMeetsOneThatComesLate) {
  TestDomain domain;
  auto o = options_on(domain.id());
  o.rejoin_after_s = 0.5;
  RunningLink agent(o);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // a few participants come and go
  ScriptedWorld world(domain.id());
  ASSERT_TRUE(eventually([&] { return world.sensors_matched(); }, 10));
  ASSERT_TRUE(world.step(0));
  world.end();
  ASSERT_TRUE(ready_within(agent.outcome, 10));
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::Finished);
}

// A second world on the domain (its own run refuses to start once it sees the first, but its
// steps may come before): its steps, its end of run and its leaving do not reach this run.
TEST(DdsSimLink, IgnoresASecondWorldOnTheDomain) {
  TestDomain domain;
  ScriptedWorld first(domain.id());
  RunningLink agent(options_on(domain.id()));
  ASSERT_TRUE(eventually([&] { return first.sensors_matched(); }, 10));
  ASSERT_TRUE(first.step(0));
  ASSERT_TRUE(first.step(1));
  {
    ScriptedWorld second(domain.id());
    ASSERT_TRUE(eventually([&] { return second.sensors_matched(); }, 10));
    second.send(2);
    second.end();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(agent.link.steps_done(), 2) << "the agent stepped for the second world";
  }
  EXPECT_FALSE(ready_within(agent.outcome, 1)) << "the second world's end or its leaving ended the run";
  ASSERT_TRUE(first.step(2));
  first.end();
  ASSERT_TRUE(ready_within(agent.outcome, 10));
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::Finished);
  EXPECT_EQ(agent.link.steps_done(), 3);
}

// An agent started on a domain where another run is going: that run's world is at step 40, and
// this agent is not its agent. It waits for its own world's step 0.
TEST(DdsSimLink, ARunAlreadyGoingOnTheDomainIsNotThisAgentsRun) {
  TestDomain domain;
  ScriptedWorld running(domain.id());
  RunningLink agent(options_on(domain.id()));
  ASSERT_TRUE(eventually([&] { return running.sensors_matched(); }, 10));
  running.send(40);
  running.end(41);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(agent.link.steps_done(), 0) << "the agent stepped for a run already going";
  EXPECT_FALSE(ready_within(agent.outcome, 0.5)) << "another run's end ended this agent";
  ScriptedWorld own(domain.id());
  ASSERT_TRUE(eventually([&] { return own.sensors_matched(); }, 10));
  ASSERT_TRUE(own.step(0));
  own.end();
  ASSERT_TRUE(ready_within(agent.outcome, 10));
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::Finished);
  EXPECT_EQ(agent.link.steps_done(), 1);
}

// A run already going sends steps the moment an agent's reader matches. Fast DDS told the
// listener of them before create_datareader returned, and an agent started beside a running
// world crashed on its reader's null pointer (5 % of late agents under load). Here the world
// writes without pause while agents are made and unmade, on this process's own intra-process
// path, where the first steps reach the reader during its creation. (The match that can come
// before the listener is covered by the DdsSimLinkLocal tests: without it, a local-link agent
// never says READY, and one of them failed in 3 runs.)
TEST(DdsSimLink, AgentsMadeAndUnmadeBesideAWorldThatNeverPausesStaySound) {
  TestDomain domain;
  ScriptedWorld running(domain.id());
  std::atomic<bool> done{false};
  std::thread world([&] {
    msg::SensorStep s;
    s.agent_id(kId);
    for (std::int64_t k = 40; !done; ++k) {
      s.step(k);
      running.sensors->write(&s);
      std::this_thread::yield();
    }
  });
  int stepped_for_that_run = 0;
  for (int i = 0; i < 100; ++i) {
    DdsSimLink link(options_on(domain.id()), answer_with_its_step, quiet_log());
    std::this_thread::sleep_for(std::chrono::milliseconds(i % 3 * 10));
    stepped_for_that_run += link.steps_done() > 0;
  }
  done = true;
  world.join();
  EXPECT_EQ(stepped_for_that_run, 0) << "agents stepped for a run already going";
}

// An agent that finds no world of its own says what it did hear (agent_main's NoWorld message).
TEST(DdsSimLink, AnAgentWithNoWorldOfItsOwnTellsWhatItHeard) {
  TestDomain domain;
  auto o = options_on(domain.id());
  o.wait_world_s = 1.5;
  {
    RunningLink alone(o);
    ASSERT_TRUE(ready_within(alone.outcome, 10));
    EXPECT_EQ(alone.outcome.get(), LinkOutcome::NoWorld);
    EXPECT_EQ(alone.link.world_heard(), WorldHeard::Nothing);
  }
  o.wait_world_s = 3;  // discovery on this process's own path takes milliseconds
  {
    ScriptedWorld silent(domain.id());
    RunningLink agent(o);
    ASSERT_TRUE(ready_within(agent.outcome, 10));
    EXPECT_EQ(agent.outcome.get(), LinkOutcome::NoWorld);
    EXPECT_EQ(agent.link.world_heard(), WorldHeard::MatchedOnly) << "a world that matched and never stepped";
  }
  {
    ScriptedWorld running(domain.id());
    RunningLink agent(o);
    ASSERT_TRUE(eventually([&] { return running.sensors_matched(); }, 10));
    running.send(40);
    ASSERT_TRUE(ready_within(agent.outcome, 10));
    EXPECT_EQ(agent.outcome.get(), LinkOutcome::NoWorld);
    EXPECT_EQ(agent.link.world_heard(), WorldHeard::OtherRunOnly);
  }
}

// A world stopped in its join ends its run at step 0: its agents, having heard no step, leave.
TEST(DdsSimLink, AWorldThatEndsBeforeItsFirstStepEndsTheAgentToo) {
  TestDomain domain;
  ScriptedWorld world(domain.id());
  RunningLink agent(options_on(domain.id()));
  ASSERT_TRUE(eventually([&] { return world.sensors_matched(); }, 10));
  // Best effort, and the agent's end of the match may come a little later: said until heard.
  bool left = false;
  for (int i = 0; i < 100 && !left; ++i) {
    world.end();
    left = ready_within(agent.outcome, 0.1);
  }
  ASSERT_TRUE(left) << "the agent waited for a world after its world ended";
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::Finished);
  EXPECT_EQ(agent.link.steps_done(), 0);
}

// Free-running (hardware in the loop), a lost step 0 is never re-sent: the agent takes the first
// world it hears, whatever the step.
TEST(DdsSimLink, FreeRunningItTakesTheFirstWorldItHearsWhateverTheStep) {
  TestDomain domain;
  ScriptedWorld world(domain.id());
  auto o = options_on(domain.id());
  o.free_running = true;
  RunningLink agent(o);
  ASSERT_TRUE(eventually([&] { return world.sensors_matched(); }, 10));
  ASSERT_TRUE(world.step(3));
  world.end(4);
  ASSERT_TRUE(ready_within(agent.outcome, 10));
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::Finished);
  EXPECT_EQ(agent.link.steps_done(), 1);
}

// Its own world gone while another world on the domain stays matched: lost at once all the same.
TEST(DdsSimLink, ItsWorldGoneIsLostThoughAnotherWorldStaysMatched) {
  TestDomain domain;
  auto own = std::make_unique<ScriptedWorld>(domain.id());
  RunningLink agent(options_on(domain.id()));
  ASSERT_TRUE(eventually([&] { return own->sensors_matched(); }, 10));
  ASSERT_TRUE(own->step(0));
  ScriptedWorld other(domain.id());
  ASSERT_TRUE(eventually([&] { return other.sensors_matched(); }, 10));
  own.reset();
  ASSERT_TRUE(ready_within(agent.outcome, 10)) << "the agent waited for its 30 s silence timeout";
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::WorldLost);
}

// ---- lockstep.transport local: the same agent, with the world's local link beside its DDS.

struct Heard {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<protocol::Command> answers;
  bool wait_for(std::size_t n) {
    std::unique_lock lock(mutex);
    return cv.wait_for(lock, std::chrono::seconds(10), [&] { return answers.size() >= n; });
  }
};

// A world with its DDS endpoints (the agent tries the link once it sees them) and its local link.
struct WorldWithLink {
  // The link first, as the world opens it (lockstep_server.cpp): an agent that sees the DDS
  // participant tries the link once.
  explicit WorldWithLink(int domain) : link(std::make_unique<server::LocalLinkServer>(domain, kId + 1, quiet_log())), dds(domain) {}
  void start() {
    link->start(
        [this](int, const protocol::Command& c) {
          std::lock_guard lock(heard.mutex);
          heard.answers.push_back(c);
          heard.cv.notify_all();
        },
        [](int, const std::string&) {});
  }
  bool step(std::int64_t k) {
    protocol::SensorBundle b;
    b.agent_id = kId;
    b.step = k;
    return link->send_sensors(kId, b) == protocol::Written::Whole && heard.wait_for(static_cast<std::size_t>(k) + 1);
  }
  Heard heard;
  std::unique_ptr<server::LocalLinkServer> link;
  ScriptedWorld dds;
};

SimLinkOptions local_options_on(int domain) {
  auto o = options_on(domain);
  o.local_link = true;
  return o;
}

TEST(DdsSimLinkLocal, StepsOverTheLinkAndFinishesAtItsEndOfRun) {
  TestDomain domain;
  WorldWithLink world(domain.id());
  RunningLink agent(local_options_on(domain.id()));
  ASSERT_TRUE(eventually([&] { return world.link->joined(kId); }, 10)) << "the agent never joined the link";
  ASSERT_TRUE(eventually([&] { return world.dds.status_writers_seen() >= 1; }, 10));
  world.start();
  ASSERT_TRUE(world.step(0));
  ASSERT_TRUE(world.step(1));
  EXPECT_EQ(world.heard.answers[1].step, 1);
  world.link->send_end(kId);
  ASSERT_TRUE(ready_within(agent.outcome, 10));
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::Finished);
  EXPECT_EQ(agent.link.steps_done(), 2);
}

TEST(DdsSimLinkLocal, AWorldWhoseLinkClosesMidRunIsLostAtOnce) {
  TestDomain domain;
  WorldWithLink world(domain.id());
  RunningLink agent(local_options_on(domain.id()));
  ASSERT_TRUE(eventually([&] { return world.link->joined(kId); }, 10));
  world.start();
  ASSERT_TRUE(world.step(0));
  world.link.reset();  // the world's process ended: its pipes close; its DDS participant is still there
  ASSERT_TRUE(ready_within(agent.outcome, 5)) << "the agent did not see its link end";
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::WorldLost);
}

TEST(DdsSimLinkLocal, StoppedWhileWaitingOnTheLinkItEndsPromptly) {
  TestDomain domain;
  WorldWithLink world(domain.id());
  auto agent = std::make_unique<RunningLink>(local_options_on(domain.id()));
  ASSERT_TRUE(eventually([&] { return world.link->joined(kId); }, 10));
  world.start();
  ASSERT_TRUE(world.step(0));  // its link thread now waits in a read for step 1
  agent->stop = true;
  ASSERT_TRUE(ready_within(agent->outcome, 5));
  EXPECT_EQ(agent->outcome.get(), LinkOutcome::Interrupted);
  auto gone = std::async(std::launch::async, [&] { agent.reset(); });
  EXPECT_EQ(gone.wait_for(std::chrono::seconds(5)), std::future_status::ready) << "the link thread's read never ended";
}

TEST(DdsSimLinkLocal, WithNoLinkHereItStepsOverDds) {
  TestDomain domain;
  ScriptedWorld world(domain.id());  // a world elsewhere: no local link in this namespace
  RunningLink agent(local_options_on(domain.id()));
  ASSERT_TRUE(eventually([&] { return world.sensors_matched(); }, 10));
  ASSERT_TRUE(world.step(0));
  world.end();
  ASSERT_TRUE(ready_within(agent.outcome, 10));
  EXPECT_EQ(agent.outcome.get(), LinkOutcome::Finished);
  EXPECT_EQ(agent.link.steps_done(), 1);
}

}  // namespace
}  // namespace swarmsweep::agent
