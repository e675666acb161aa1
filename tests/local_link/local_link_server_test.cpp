#include "local_link_server.hpp"
#include "swarmsweep/protocol/local_socket.hpp"
#include "swarmsweep/protocol/step_codec.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace swarmsweep::server {
namespace {

namespace p = protocol;
using namespace std::chrono_literals;

// Socket names only: far from any real DDS domain, and apart for parallel test processes.
int test_domain(int k) { return 1'000'000 + static_cast<int>(::getpid()) * 10 + k; }

std::shared_ptr<spdlog::logger> quiet() { return std::make_shared<spdlog::logger>("link", std::make_shared<spdlog::sinks::null_sink_mt>()); }

// An agent's end: joins with its pipes.
struct FakeAgent {
  FakeAgent(int domain, int id) : ends(p::join_local_link(domain, id)) {
    if (!ends.valid()) throw std::runtime_error("cannot join");
  }
  ~FakeAgent() { p::close_ends(ends); }
  // 1: a frame (in, size), 0: the pipe ended, else an error or a time-out.
  int receive(int timeout_ms = 5000) {
    while (!reader.next(in, size)) {
      const int got = reader.fill(ends.read_fd, timeout_ms);
      if (got != 1) return got;
    }
    return 1;
  }
  bool send(const std::vector<std::uint8_t>& message) { return p::write_frame(ends.write_fd, message) == p::Written::Whole; }
  p::LinkEnds ends;
  p::FrameReader reader;
  std::vector<std::uint8_t> out;
  const std::uint8_t* in = nullptr;
  std::size_t size = 0;
};

// What the handlers saw, for the test thread to wait on.
struct Seen {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<p::Command> commands;
  std::vector<int> lost;
  template <class Pred>
  bool wait(Pred pred) {
    std::unique_lock lock(mutex);
    return cv.wait_for(lock, 10s, pred);
  }
};

bool eventually(const std::function<bool()>& pred) {
  for (int i = 0; i < 1000; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

void start(LocalLinkServer& server, Seen& seen) {
  server.start(
      [&](int, const p::Command& c) {
        std::lock_guard lock(seen.mutex);
        seen.commands.push_back(c);
        seen.cv.notify_all();
      },
      [&](int id, const std::string&) {
        std::lock_guard lock(seen.mutex);
        seen.lost.push_back(id);
        seen.cv.notify_all();
      });
}

// A world's link with one agent joined, started. `seen` first: the link's thread reports into it
// until the server is gone.
struct StartedWithOneAgent {
  StartedWithOneAgent(int k, int agents, int id) : server(test_domain(k), agents, quiet()), agent(test_domain(k), id) {
    joined = eventually([&] { return server.joined(id); });
    start(server, seen);
  }
  Seen seen;
  LocalLinkServer server;
  FakeAgent agent;
  bool joined = false;
};

TEST(LocalLinkServer, AnAgentJoinsGetsItsStepAndIsHeard) {
  StartedWithOneAgent link(0, 3, 1);
  ASSERT_TRUE(link.joined);
  auto& [seen, server, agent, joined] = link;
  EXPECT_FALSE(server.joined(0));

  p::SensorBundle bundle;
  bundle.agent_id = 1;
  bundle.step = 5;
  bundle.obstacles = {{1, 2, 3}};
  ASSERT_EQ(server.send_sensors(1, bundle), p::Written::Whole);
  ASSERT_EQ(agent.receive(), 1);
  p::SensorBundle got;
  p::decode_sensors(agent.in, agent.size, got);
  EXPECT_EQ(got, bundle);

  p::Command answer;
  answer.agent_id = 1;
  answer.step = 5;
  answer.body_vx = 0.25;
  p::encode_answer(answer, agent.out);
  ASSERT_TRUE(agent.send(agent.out));
  ASSERT_TRUE(seen.wait([&] { return !seen.commands.empty(); }));
  EXPECT_EQ(seen.commands.front(), answer);

  server.send_end(1);
  ASSERT_EQ(agent.receive(), 1);
  EXPECT_EQ(p::kind_of(agent.in, agent.size), p::StepMessage::EndOfRun);
}

TEST(LocalLinkServer, AnAgentWhoseLinkClosesIsLostAtOnceAndSendsFail) {
  LocalLinkServer server(test_domain(1), 2, quiet());
  auto agent = std::make_unique<FakeAgent>(test_domain(1), 0);
  ASSERT_TRUE(eventually([&] { return server.joined(0); }));
  Seen seen;
  start(server, seen);
  agent.reset();  // the process ended
  ASSERT_TRUE(seen.wait([&] { return !seen.lost.empty(); }));
  EXPECT_EQ(seen.lost, std::vector<int>{0});
  EXPECT_TRUE(server.joined(0));
  EXPECT_FALSE(server.connected(0));
  EXPECT_EQ(server.send_sensors(0, p::SensorBundle{}), p::Written::ReaderGone);
}

TEST(LocalLinkServer, AMalformedAnswerLosesTheAgent) {
  StartedWithOneAgent link(2, 1, 0);
  ASSERT_TRUE(link.joined);
  auto& [seen, server, agent, joined] = link;
  ASSERT_TRUE(agent.send({static_cast<std::uint8_t>(p::StepMessage::Answer), 1, 2}));
  ASSERT_TRUE(seen.wait([&] { return !seen.lost.empty(); }));
  EXPECT_TRUE(seen.commands.empty());
  EXPECT_EQ(agent.receive(), 0);  // the world ended the link
}

TEST(LocalLinkServer, AnIdOutsideTheRunIsRefused) {
  LocalLinkServer server(test_domain(3), 3, quiet());
  FakeAgent agent(test_domain(3), 3);
  EXPECT_EQ(agent.receive(), 0);
  for (int id = 0; id < 3; ++id) EXPECT_FALSE(server.joined(id));
}

TEST(LocalLinkServer, AgentsWaitingAtStartAreTakenAndLaterOnesRefused) {
  LocalLinkServer server(test_domain(4), 2, quiet());
  FakeAgent early(test_domain(4), 0);  // possibly not yet accepted when start() is called
  Seen seen;
  start(server, seen);
  EXPECT_TRUE(server.joined(0));
  EXPECT_FALSE(p::join_local_link(test_domain(4), 1).valid());  // the late one stays on DDS
  EXPECT_FALSE(server.joined(1));
}

TEST(LocalLinkServer, TheNewestConnectionOfAnAgentWins) {
  LocalLinkServer server(test_domain(5), 1, quiet());
  FakeAgent first(test_domain(5), 0);
  ASSERT_TRUE(eventually([&] { return server.joined(0); }));
  FakeAgent second(test_domain(5), 0);
  EXPECT_EQ(first.receive(), 0);  // replaced: closed by the world
  Seen seen;
  start(server, seen);
  ASSERT_EQ(server.send_sensors(0, p::SensorBundle{}), p::Written::Whole);
  EXPECT_EQ(second.receive(), 1);
}

TEST(LocalLinkServer, AFrameTooLongLosesTheAgent) {
  StartedWithOneAgent link(7, 1, 0);
  ASSERT_TRUE(link.joined);
  auto& [seen, server, agent, joined] = link;
  const std::uint32_t huge = 1u << 30;  // a length no step has
  ASSERT_EQ(::write(agent.ends.write_fd, &huge, sizeof huge), static_cast<ssize_t>(sizeof huge));
  ASSERT_TRUE(seen.wait([&] { return !seen.lost.empty(); }));
  EXPECT_EQ(agent.receive(), 0);
}

TEST(LocalLinkServer, AnswersSplitAcrossReadsAndTwoInOneReadAreAllHeard) {
  StartedWithOneAgent link(8, 1, 0);
  ASSERT_TRUE(link.joined);
  auto& [seen, server, agent, joined] = link;
  p::Command a, b;
  a.step = 1;
  b.step = 2;
  std::vector<std::uint8_t> first, second;
  p::encode_answer(a, first);
  p::encode_answer(b, second);
  std::vector<std::uint8_t> bytes;
  for (const auto* m : {&first, &second}) {
    const auto length = static_cast<std::uint32_t>(m->size());
    const auto* l = reinterpret_cast<const std::uint8_t*>(&length);
    bytes.insert(bytes.end(), l, l + sizeof length);
    bytes.insert(bytes.end(), m->begin(), m->end());
  }
  const std::size_t cut = 7;  // inside the first frame
  ASSERT_EQ(::write(agent.ends.write_fd, bytes.data(), cut), static_cast<ssize_t>(cut));
  std::this_thread::sleep_for(50ms);
  ASSERT_EQ(::write(agent.ends.write_fd, bytes.data() + cut, bytes.size() - cut), static_cast<ssize_t>(bytes.size() - cut));
  ASSERT_TRUE(seen.wait([&] { return seen.commands.size() == 2; }));
  EXPECT_EQ(seen.commands[0], a);
  EXPECT_EQ(seen.commands[1], b);
  EXPECT_TRUE(seen.lost.empty());
}

TEST(LocalLinkServer, ASecondWorldOnTheSameDomainIsRefused) {
  LocalLinkServer server(test_domain(6), 1, quiet());
  EXPECT_THROW(LocalLinkServer(test_domain(6), 1, quiet()), std::runtime_error);
}

}  // namespace
}  // namespace swarmsweep::server
