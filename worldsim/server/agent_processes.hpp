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
  // Two processes or more that each said READY for `id` within `window` of `now` (agents repeat
  // READY every second until the world steps; a killed one falls silent): the error, or nothing.
  std::optional<std::string> live_duplicate(double window_s, Clock::time_point now) const;
  // An answer to one of `id`'s steps from `writer`: the error when another writer has answered
  // for it before, else nothing (the first answer names the agent's writer).
  std::optional<std::string> answered_by(int id, const WriterId& writer);

 private:
  std::string process(const WriterId& writer) const;
  std::string two(int id, const WriterId& a, const WriterId& b) const;

  struct Ready {
    WriterId writer;
    Clock::time_point last;
  };
  std::vector<std::vector<Ready>> ready_;  // per agent, each process's status writer
  std::vector<std::optional<WriterId>> answerer_;
  std::map<std::array<std::uint8_t, 12>, std::string> who_;  // participant prefix -> "pid P on H"
};

}  // namespace swarmsweep::server
