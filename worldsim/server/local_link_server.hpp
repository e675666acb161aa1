// The world's end of the local lockstep link (lockstep.transport: local; local_socket.hpp). While
// the swarm joins it accepts the agents of this machine; from start() on, one thread of its own
// receives their answers and hands them to the lockstep, which sends their steps here instead of
// over DDS. An agent whose pipe closes is reported lost at once: its process has ended.
#pragma once

#include "swarmsweep/protocol/local_socket.hpp"
#include "swarmsweep/protocol/step_data.hpp"

#include <spdlog/logger.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace swarmsweep::server {

class LocalLinkServer {
 public:
  using CommandHandler = std::function<void(int id, const protocol::Command&)>;
  using LostHandler = std::function<void(int id, const std::string& why)>;

  // Throws std::runtime_error when the domain's address is taken (another world on this
  // machine has this DDS domain) or no socket can be made.
  LocalLinkServer(int domain, int agents, std::shared_ptr<spdlog::logger> log);
  ~LocalLinkServer();
  LocalLinkServer(const LocalLinkServer&) = delete;
  LocalLinkServer& operator=(const LocalLinkServer&) = delete;

  bool joined(int id) const;     // said hello over the link (and may be gone since)
  bool connected(int id) const;  // joined and not gone
  // Stops accepting (a later connection is refused); the handlers run on the
  // link's receive thread and must not call back into this object's receive side.
  void start(CommandHandler on_command, LostHandler on_lost);
  // Gone: this agent's link was lost before, or its reader now is (its process ended).
  protocol::Written send_sensors(int id, const protocol::SensorBundle& bundle);
  void send_end(int id);

 private:
  void accept_loop();
  bool accept_one();  // false: none was waiting (a non-blocking listener)
  void receive_loop();
  void wake() const;
  void lose(int id, const std::string& why);

  int agents_;
  std::shared_ptr<spdlog::logger> log_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;
  mutable std::mutex mutex_;  // ends_ while joining; the write ends and the send buffer always
  std::vector<protocol::LinkEnds> ends_;
  std::unique_ptr<std::atomic<bool>[]> gone_;
  std::vector<std::uint8_t> send_buffer_;
  CommandHandler on_command_;
  LostHandler on_lost_;
  std::atomic<bool> stopping_{false};
  std::thread accept_thread_, receive_thread_;
};

}  // namespace swarmsweep::server
