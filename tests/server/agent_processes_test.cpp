#include "agent_processes.hpp"

#include <gtest/gtest.h>

using swarmsweep::server::AgentProcesses;
using namespace std::chrono_literals;

namespace {
// A writer of participant `process`; `entity` tells a process's writers apart.
AgentProcesses::WriterId writer(std::uint8_t process, std::uint8_t entity = 1) {
  AgentProcesses::WriterId w{};
  w[0] = process;
  w[15] = entity;
  return w;
}
const auto t0 = AgentProcesses::Clock::now();
}  // namespace

TEST(AgentProcesses, OneProcessRepeatingReadyIsNoDuplicate) {
  AgentProcesses p(3);
  EXPECT_FALSE(p.said_ready(1, writer(7), "pid 70 on a", t0));
  EXPECT_FALSE(p.said_ready(1, writer(7), "pid 70 on a", t0 + 1s));
  EXPECT_FALSE(p.live_duplicate(4, t0 + 1s));
}

TEST(AgentProcesses, TwoLiveProcessesForOneIdAreNamedInTheError) {
  AgentProcesses p(3);
  p.said_ready(0, writer(6), "pid 60 on a", t0);
  p.said_ready(1, writer(7), "pid 70 on a", t0);
  EXPECT_TRUE(p.said_ready(1, writer(8), "pid 80 on b", t0 + 1s));
  const auto error = p.live_duplicate(4, t0 + 2s);
  ASSERT_TRUE(error);
  EXPECT_EQ(*error, "two agent processes say they are agent 1 (pid 70 on a, pid 80 on b): give every agent its own --id");
}

TEST(AgentProcesses, AProcessSilentLongerThanTheWindowIsNoLongerLive) {
  AgentProcesses p(2);
  p.said_ready(1, writer(7), "pid 70 on a", t0);  // then killed: it says READY no more
  p.said_ready(1, writer(8), "pid 80 on a", t0 + 3s);  // restarted with the same id
  EXPECT_TRUE(p.live_duplicate(4, t0 + 3s));
  EXPECT_FALSE(p.live_duplicate(4, t0 + 5s));
  p.said_ready(1, writer(7), "pid 70 on a", t0 + 6s);  // it was alive after all
  EXPECT_TRUE(p.live_duplicate(4, t0 + 6s));
}

TEST(AgentProcesses, TheSameProcessOnTwoIdsIsNoDuplicate) {
  AgentProcesses p(3);
  p.said_ready(0, writer(7, 1), "pid 70 on a", t0);
  p.said_ready(1, writer(7, 2), "pid 70 on a", t0);
  EXPECT_FALSE(p.live_duplicate(4, t0));
}

TEST(AgentProcesses, ASecondWriterAnsweringForAnAgentIsAnError) {
  AgentProcesses p(3);
  p.said_ready(2, writer(7, 1), "pid 70 on a", t0);
  p.said_ready(2, writer(8, 1), "pid 80 on b", t0);
  EXPECT_FALSE(p.answered_by(2, writer(7, 2)));  // the first answer names the agent's writer
  EXPECT_FALSE(p.answered_by(2, writer(7, 2)));
  EXPECT_FALSE(p.answered_by(1, writer(8, 3)));  // another agent's own first answer
  const auto error = p.answered_by(2, writer(8, 2));
  ASSERT_TRUE(error);
  EXPECT_EQ(*error, "two agent processes say they are agent 2 (pid 70 on a, pid 80 on b): give every agent its own --id");
}

TEST(AgentProcesses, AnAnswerOverDdsForAnAgentOnTheLocalLinkIsAnError) {
  AgentProcesses p(1);
  EXPECT_FALSE(p.answered_by(0, AgentProcesses::kLocalLink));
  const auto error = p.answered_by(0, writer(9));
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("(one over the local link, one that never said READY)"), std::string::npos) << *error;
}

TEST(AgentProcesses, IdsOutsideTheRunAreIgnored) {
  AgentProcesses p(2);
  EXPECT_FALSE(p.said_ready(-1, writer(1), "x", t0));
  EXPECT_FALSE(p.said_ready(2, writer(1), "x", t0));
  EXPECT_FALSE(p.answered_by(5, writer(1)));
  EXPECT_FALSE(p.live_duplicate(4, t0));
}
