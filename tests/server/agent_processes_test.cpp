#include "agent_processes.hpp"

#include <gtest/gtest.h>

using swarmsweep::server::AgentProcesses;
using Answer = AgentProcesses::Answer;

namespace {
// A writer of participant `process`; `entity` tells a process's writers apart.
AgentProcesses::WriterId writer(std::uint8_t process, std::uint8_t entity = 1) {
  AgentProcesses::WriterId w{};
  w[0] = process;
  w[15] = entity;
  return w;
}
const auto t0 = AgentProcesses::Clock::now();
AgentProcesses::Clock::time_point at(double s) {
  return t0 + std::chrono::duration_cast<AgentProcesses::Clock::duration>(std::chrono::duration<double>(s));
}
constexpr double kWindow = 3, kQuiet = 1;

// READY from `w` at t0 + each of `seconds`.
void ready(AgentProcesses& p, int id, const AgentProcesses::WriterId& w, const std::string& who,
           std::initializer_list<double> seconds) {
  for (const double s : seconds) {
    p.said_ready(id, w, who, at(s));
  }
}
}  // namespace

TEST(AgentProcesses, OneProcessRepeatingReadyIsNoDuplicate) {
  AgentProcesses p(3);
  EXPECT_FALSE(p.said_ready(1, writer(7), "pid 70 on a", t0));
  EXPECT_FALSE(p.said_ready(1, writer(7), "pid 70 on a", at(1)));
  EXPECT_FALSE(p.live_duplicate(kWindow, at(1)));
}

TEST(AgentProcesses, TwoProcessesRepeatingReadyForOneIdAreNamedInTheError) {
  AgentProcesses p(3);
  ready(p, 0, writer(6), "pid 60 on a", {0, 1});
  ready(p, 1, writer(7), "pid 70 on a", {0, 1});
  EXPECT_TRUE(p.said_ready(1, writer(8), "pid 80 on b", at(1)));  // "another process": a warning
  EXPECT_FALSE(p.live_duplicate(kWindow, at(1))) << "heard once, it may be a replay";
  ready(p, 1, writer(8), "pid 80 on b", {2});
  const auto error = p.live_duplicate(kWindow, at(2));
  ASSERT_TRUE(error);
  EXPECT_EQ(*error, "two agent processes say they are agent 1 (pid 70 on a, pid 80 on b): give every agent its own --id");
}

// The status topic keeps its last READY for late readers: an agent of a run already stepping
// (which says READY no more) reaches a new world once, beside that world's own agent.
TEST(AgentProcesses, AReplayedReadyIsNoLiveProcess) {
  AgentProcesses p(2);
  ready(p, 1, writer(7), "pid 70 on a", {0});
  ready(p, 1, writer(8), "pid 80 on a", {0, 1, 2, 3});
  EXPECT_FALSE(p.live_duplicate(kWindow, at(3)));
}

TEST(AgentProcesses, AProcessSilentLongerThanTheWindowIsNoLongerLive) {
  AgentProcesses p(2);
  ready(p, 1, writer(7), "pid 70 on a", {0, 1});  // then killed: it says READY no more
  ready(p, 1, writer(8), "pid 80 on a", {2, 3});  // restarted with the same id
  EXPECT_TRUE(p.live_duplicate(kWindow, at(3)));
  EXPECT_FALSE(p.live_duplicate(kWindow, at(4.5)));
  ready(p, 1, writer(7), "pid 70 on a", {5});  // it was alive after all
  EXPECT_TRUE(p.live_duplicate(kWindow, at(5)));
}

TEST(AgentProcesses, TheSameProcessOnTwoIdsIsNoDuplicate) {
  AgentProcesses p(3);
  ready(p, 0, writer(7, 1), "pid 70 on a", {0, 1});
  ready(p, 1, writer(7, 2), "pid 70 on a", {0, 1});
  EXPECT_FALSE(p.live_duplicate(kWindow, at(1)));
}

TEST(AgentProcesses, ASecondWriterAnsweringWhileTheAgentsAnswersIsAnError) {
  AgentProcesses p(3);
  ready(p, 2, writer(7, 1), "pid 70 on a", {0});
  ready(p, 2, writer(8, 1), "pid 80 on b", {0});
  EXPECT_EQ(p.answered_by(2, writer(7, 2), t0, kQuiet), Answer::First);
  EXPECT_EQ(p.answered_by(2, writer(7, 2), at(0.1), kQuiet), Answer::Known);
  EXPECT_EQ(p.answered_by(1, writer(8, 3), at(0.1), kQuiet), Answer::First);  // another agent's own
  EXPECT_EQ(p.answered_by(2, writer(8, 2), at(0.15), kQuiet), Answer::WhileAnswering);
  EXPECT_EQ(p.two_answering(2, writer(8, 2)),
            "two agent processes say they are agent 2 (pid 70 on a, pid 80 on b): give every agent its own --id");
}

TEST(AgentProcesses, AnotherWriterAfterTheAgentFellSilentIsARestart) {
  AgentProcesses p(1);
  EXPECT_EQ(p.answered_by(0, writer(7), t0, kQuiet), Answer::First);
  EXPECT_EQ(p.answered_by(0, writer(7), at(1), kQuiet), Answer::Known);
  EXPECT_EQ(p.answered_by(0, writer(8), at(2.5), kQuiet), Answer::AfterSilence);  // killed, restarted
  EXPECT_EQ(p.answered_by(0, writer(8), at(2.6), kQuiet), Answer::Known);
  EXPECT_EQ(p.answered_by(0, writer(7), at(2.7), kQuiet), Answer::WhileAnswering) << "the first was alive after all";
}

TEST(AgentProcesses, AnAnswerOverDdsForAnAgentOnTheLocalLinkIsAnError) {
  AgentProcesses p(1);
  EXPECT_EQ(p.answered_by(0, AgentProcesses::kLocalLink, t0, kQuiet), Answer::First);
  EXPECT_EQ(p.answered_by(0, writer(9), at(0.1), kQuiet), Answer::WhileAnswering);
  EXPECT_NE(p.two_answering(0, writer(9)).find("(one over the local link, one that never said READY)"), std::string::npos);
}

TEST(AgentProcesses, IdsOutsideTheRunAreIgnored) {
  AgentProcesses p(2);
  EXPECT_FALSE(p.said_ready(-1, writer(1), "x", t0));
  EXPECT_FALSE(p.said_ready(2, writer(1), "x", t0));
  EXPECT_EQ(p.answered_by(5, writer(1), t0, kQuiet), Answer::Known);
  EXPECT_FALSE(p.live_duplicate(kWindow, t0));
}
