// Which processes speak for each agent id. Two live processes that say they are one agent would
// fly one UAV from two controllers, the world taking whichever answer came first: the run must not
// go on. Plain C++ (a writer is named by its 16 GUID bytes), so that it is tested without DDS.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace swarmsweep::server {

class AgentProcesses {
 public:
  using WriterId = std::array<std::uint8_t, 16>;  // a DDS GUID: participant prefix (12) + entity (4)
  using Clock = std::chrono::steady_clock;
  static constexpr WriterId kLocalLink{};  // answers over the local link name no writer

  explicit AgentProcesses(int agents);

  // A READY from `writer`, whose process is `who` ("pid 12 on host"). True when another process
  // has said it is this agent before: worth a warning (it may also be a restarted agent).
  bool said_ready(int id, const WriterId& writer, const std::string& who, Clock::time_point now);
  // Two processes that each said READY for one id twice or more, the last time within `window_s`
  // of `now`: the error naming them, or nothing. Agents repeat READY every second until the world
  // steps, and a killed one falls silent. A writer heard once may be a replay: the status topic
  // keeps its last READY for late readers, also that of an agent of a run already stepping.
  std::optional<std::string> live_duplicate(double window_s, Clock::time_point now) const;

  enum class Answer {
    Known,           // from the writer that answers for this agent
    First,           // the first answer: its writer now answers for this agent
    AfterSilence,    // another writer, after the agent's had been silent over `quiet_s` (a restart)
    WhileAnswering,  // another writer while the agent's answers: two processes (see two_answering)
  };
  Answer answered_by(int id, const WriterId& writer, Clock::time_point now, double quiet_s);
  // After WhileAnswering: the error naming the agent's writer's process and `writer`'s.
  std::string two_answering(int id, const WriterId& writer) const;

 private:
  std::string process(const WriterId& writer) const;
  std::string two(int id, const WriterId& a, const WriterId& b) const;

  struct Heard {
    WriterId writer;
    Clock::time_point last;
    int times = 0;
  };
  std::vector<std::vector<Heard>> ready_;         // per agent, each process's status writer
  std::vector<std::optional<Heard>> answerer_;    // per agent, the writer of its answers
  std::map<std::array<std::uint8_t, 12>, std::string> who_;  // participant prefix -> "pid P on H"
};

}  // namespace swarmsweep::server
