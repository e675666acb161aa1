// The monitor's web page: static files from monitor/web, a Server-Sent Events stream of the
// EventHub's latest events (/events), a JSON snapshot of them (/api/state), and replay controls
// (POST /api/control). Runs its own threads; the run never waits for it.
#pragma once

#include "event_hub.hpp"

#include <spdlog/logger.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

namespace swarmsweep::monitor {

// Where the page's files are: $SWARMSWEEP_WEB_DIR, else the source tree's monitor/web.
std::filesystem::path default_web_dir();

class WebServer {
 public:
  // Reads the page's files now: throws std::runtime_error naming a missing one.
  WebServer(EventHub& hub, const std::filesystem::path& web_dir, std::shared_ptr<spdlog::logger> log);
  ~WebServer();
  // Answers POST /api/control with a JSON body; returns the JSON reply or throws std::invalid_argument.
  void on_control(std::function<std::string(const std::string&)> handler);
  // Binds and serves in the background; throws std::runtime_error when the port cannot be bound.
  // Returns the bound port (port 0 picks a free one).
  int start(const std::string& host, int port);
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmsweep::monitor
