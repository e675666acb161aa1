#include "event_hub.hpp"

#include <algorithm>

namespace swarmsweep::monitor {

void EventHub::publish(const std::string& kind, std::string json) {
  {
    std::lock_guard lock(mutex_);
    auto& e = latest_[kind];
    e.kind = kind;
    e.data = std::move(json);
    e.version = ++version_;
  }
  cv_.notify_all();
}

void EventHub::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    ++version_;
  }
  cv_.notify_all();
}

bool EventHub::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

std::vector<Event> EventHub::wait_newer(std::uint64_t& seen, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return version_ > seen; });
  std::vector<Event> out;
  for (const auto& [kind, e] : latest_) {
    if (e.version > seen) out.push_back(e);
  }
  std::sort(out.begin(), out.end(), [](const Event& a, const Event& b) { return a.version < b.version; });
  seen = version_;
  return out;
}

std::map<std::string, std::string> EventHub::snapshot() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, std::string> out;
  for (const auto& [kind, e] : latest_) out[kind] = e.data;
  return out;
}

}  // namespace swarmsweep::monitor
