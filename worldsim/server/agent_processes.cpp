#include "agent_processes.hpp"

#include <algorithm>

namespace swarmsweep::server {

namespace {
std::array<std::uint8_t, 12> prefix_of(const AgentProcesses::WriterId& w) {
  std::array<std::uint8_t, 12> p{};
  std::copy_n(w.begin(), p.size(), p.begin());
  return p;
}
}  // namespace

AgentProcesses::AgentProcesses(int agents)
    : ready_(static_cast<std::size_t>(std::max(agents, 0))), answerer_(ready_.size()) {}

bool AgentProcesses::said_ready(int id, const WriterId& writer, const std::string& who, Clock::time_point now) {
  if (id < 0 || static_cast<std::size_t>(id) >= ready_.size()) return false;
  who_[prefix_of(writer)] = who;
  auto& seen = ready_[static_cast<std::size_t>(id)];
  const auto it = std::find_if(seen.begin(), seen.end(), [&](const Ready& r) { return r.writer == writer; });
  if (it != seen.end()) {
    it->last = now;
    return false;
  }
  seen.push_back({writer, now});
  return seen.size() > 1;
}

std::optional<std::string> AgentProcesses::live_duplicate(double window_s, Clock::time_point now) const {
  const auto window = std::chrono::duration<double>(window_s);
  for (std::size_t id = 0; id < ready_.size(); ++id) {
    std::vector<const WriterId*> live;
    for (const auto& r : ready_[id]) {
      if (now - r.last <= window) live.push_back(&r.writer);
    }
    if (live.size() > 1) return two(static_cast<int>(id), *live[0], *live[1]);
  }
  return std::nullopt;
}

std::optional<std::string> AgentProcesses::answered_by(int id, const WriterId& writer) {
  if (id < 0 || static_cast<std::size_t>(id) >= answerer_.size()) return std::nullopt;
  auto& first = answerer_[static_cast<std::size_t>(id)];
  if (!first) first = writer;
  if (*first == writer) return std::nullopt;
  return two(id, *first, writer);
}

std::string AgentProcesses::process(const WriterId& writer) const {
  if (writer == kLocalLink) return "one over the local link";
  const auto it = who_.find(prefix_of(writer));
  return it == who_.end() ? "one that never said READY" : it->second;
}

std::string AgentProcesses::two(int id, const WriterId& a, const WriterId& b) const {
  return "two agent processes say they are agent " + std::to_string(id) + " (" + process(a) + ", " + process(b) +
         "): give every agent its own --id";
}

}  // namespace swarmsweep::server
