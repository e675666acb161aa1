// The latest of each kind of event (setup, state, heatmap, end, ...) for the web page's clients.
// Publishing never blocks and never queues: a client that falls behind skips to the newest value
// of each kind, so a slow browser cannot hold up the run or grow the monitor's memory.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace swarmsweep::monitor {

struct Event {
  std::string kind;  // SSE event name
  std::string data;  // JSON
  std::uint64_t version = 0;
};

class EventHub {
 public:
  void publish(const std::string& kind, std::string json);
  void close();  // the run is over: streams end after delivering what is there
  bool closed() const;
  // Events newer than `seen` (updated), oldest first; waits up to `timeout` for one.
  std::vector<Event> wait_newer(std::uint64_t& seen, std::chrono::milliseconds timeout);
  // The latest of each kind now (for /api/state and tests).
  std::map<std::string, std::string> snapshot() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, Event> latest_;
  std::uint64_t version_ = 0;
  bool closed_ = false;
};

}  // namespace swarmsweep::monitor
