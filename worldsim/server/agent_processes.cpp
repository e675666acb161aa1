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
  auto it = std::find_if(seen.begin(), seen.end(), [&](const Heard& h) { return h.writer == writer; });
  const bool another = it == seen.end() && !seen.empty();
  if (it == seen.end()) it = seen.insert(seen.end(), {writer, now, 0});
  it->last = now;
  ++it->times;
  return another;
}

std::optional<std::string> AgentProcesses::live_duplicate(double window_s, Clock::time_point now) const {
  const auto window = std::chrono::duration<double>(window_s);
  for (std::size_t id = 0; id < ready_.size(); ++id) {
    std::vector<const WriterId*> live;
    for (const auto& h : ready_[id]) {
      if (h.times >= 2 && now - h.last <= window) live.push_back(&h.writer);
    }
    if (live.size() > 1) return two(static_cast<int>(id), *live[0], *live[1]);
  }
  return std::nullopt;
}

AgentProcesses::Answer AgentProcesses::answered_by(int id, const WriterId& writer, Clock::time_point now,
                                                   double quiet_s) {
  if (id < 0 || static_cast<std::size_t>(id) >= answerer_.size()) return Answer::Known;
  auto& current = answerer_[static_cast<std::size_t>(id)];
  if (!current) {
    current = Heard{writer, now, 1};
    return Answer::First;
  }
  if (current->writer == writer) {
    current->last = now;
    return Answer::Known;
  }
  if (now - current->last <= std::chrono::duration<double>(quiet_s)) return Answer::WhileAnswering;
  current = Heard{writer, now, 1};
  return Answer::AfterSilence;
}

std::string AgentProcesses::two_answering(int id, const WriterId& writer) const {
  const auto& current = answerer_.at(static_cast<std::size_t>(id));
  return two(id, current ? current->writer : writer, writer);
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
