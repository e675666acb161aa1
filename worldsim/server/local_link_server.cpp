#include "local_link_server.hpp"

#include "swarmsweep/protocol/local_socket.hpp"
#include "swarmsweep/protocol/step_codec.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace swarmsweep::server {

namespace p = protocol;

LocalLinkServer::LocalLinkServer(int domain, int agents, std::shared_ptr<spdlog::logger> log)
    : agents_(agents), log_(std::move(log)), ends_(static_cast<std::size_t>(agents)),
      gone_(new std::atomic<bool>[static_cast<std::size_t>(agents)]) {
  for (int i = 0; i < agents; ++i) gone_[static_cast<std::size_t>(i)] = false;
  listen_fd_ = p::listen_local_link(domain);
  if (listen_fd_ < 0) {
    throw std::runtime_error(errno == EADDRINUSE
                                 ? "another world on this machine runs DDS domain " + std::to_string(domain) +
                                       " (its local lockstep link is taken): give this run another lockstep.domain"
                                 : std::string("cannot open the local lockstep link: ") + std::strerror(errno));
  }
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) {
    p::close_fd(listen_fd_);
    throw std::runtime_error(std::string("cannot make an eventfd: ") + std::strerror(errno));
  }
  accept_thread_ = std::thread([this] { accept_loop(); });
}

LocalLinkServer::~LocalLinkServer() {
  stopping_ = true;
  wake();
  if (accept_thread_.joinable()) accept_thread_.join();
  if (receive_thread_.joinable()) receive_thread_.join();
  p::close_fd(listen_fd_);
  for (auto& e : ends_) p::close_ends(e);
  p::close_fd(wake_fd_);
}

void LocalLinkServer::wake() const {
  const std::uint64_t one = 1;
  [[maybe_unused]] const auto n = ::write(wake_fd_, &one, sizeof one);
}

bool LocalLinkServer::connected(int id) const { return joined(id) && !gone_[static_cast<std::size_t>(id)]; }

bool LocalLinkServer::joined(int id) const {
  if (id < 0 || id >= agents_) return false;
  std::lock_guard lock(mutex_);
  return ends_[static_cast<std::size_t>(id)].read_fd >= 0;
}

void LocalLinkServer::accept_loop() {
  while (!stopping_) {
    pollfd watch[2] = {{listen_fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
    if (::poll(watch, 2, -1) < 0) {
      if (errno == EINTR) continue;
      log_->error("local lockstep link: poll failed ({}): no more agents join over it", std::strerror(errno));
      return;
    }
    if (watch[1].revents) return;
    if (watch[0].revents & POLLIN) accept_one();
  }
}

// An agent connects, says who it is and hands over its pipes. Only processes of this world's
// own user may join.
bool LocalLinkServer::accept_one() {
  p::Joiner joiner;
  if (!p::accept_local_link(listen_fd_, joiner)) return false;
  if (joiner.id < 0 || joiner.id >= agents_) {
    log_->warn("local lockstep link: refused a process (user {}) that is not an agent of this run (id {})",
               joiner.peer_uid, joiner.id);
    p::close_ends(joiner.ends);
    return true;
  }
  // The newest connection of an agent wins: it joined again (a new participant, or a restart).
  std::lock_guard lock(mutex_);
  auto& slot = ends_[static_cast<std::size_t>(joiner.id)];
  p::close_ends(slot);
  slot = joiner.ends;
  return true;
}

void LocalLinkServer::start(CommandHandler on_command, LostHandler on_lost) {
  on_command_ = std::move(on_command);
  on_lost_ = std::move(on_lost);
  wake();
  if (accept_thread_.joinable()) accept_thread_.join();
  // Drain the wake-up. An agent connects and says hello before it announces READY over DDS, so
  // every agent the lockstep saw READY is in the backlog now: take them all (the choice of link
  // must not depend on a race between the two threads), then refuse later connections.
  std::uint64_t drained = 0;
  [[maybe_unused]] const auto n = ::read(wake_fd_, &drained, sizeof drained);
  ::fcntl(listen_fd_, F_SETFL, ::fcntl(listen_fd_, F_GETFL) | O_NONBLOCK);
  while (accept_one()) {
  }
  p::close_fd(listen_fd_);
  listen_fd_ = -1;
  receive_thread_ = std::thread([this] { receive_loop(); });
}

void LocalLinkServer::lose(int id, const std::string& why) {
  auto& gone = gone_[static_cast<std::size_t>(id)];
  if (gone.exchange(true)) return;
  {
    std::lock_guard lock(mutex_);  // the agent, if alive, sees its pipe end
    auto& e = ends_[static_cast<std::size_t>(id)];
    p::close_fd(e.write_fd);
    e.write_fd = -1;
  }
  on_lost_(id, why);
}

// epoll, not poll: a hundred agents' answers wake this thread several times a step, and poll
// would walk every fd each time.
void LocalLinkServer::receive_loop() {
  const int ep = ::epoll_create1(EPOLL_CLOEXEC);
  constexpr std::uint32_t kWake = 0xffffffffu;
  auto watch = [ep](int fd, std::uint32_t tag) {
    epoll_event e{};
    e.events = EPOLLIN;
    e.data.u32 = tag;
    return ::epoll_ctl(ep, EPOLL_CTL_ADD, fd, &e) == 0;
  };
  bool ok = ep >= 0 && watch(wake_fd_, kWake);
  for (int id = 0; ok && id < agents_; ++id) {
    const int fd = ends_[static_cast<std::size_t>(id)].read_fd;
    if (fd >= 0) ok = watch(fd, static_cast<std::uint32_t>(id));
  }
  if (!ok) {
    log_->error("local lockstep link: epoll failed ({})", std::strerror(errno));
    for (int id = 0; id < agents_; ++id) {
      if (ends_[static_cast<std::size_t>(id)].read_fd >= 0) lose(id, "the world's local link failed");
    }
    p::close_fd(ep);
    return;
  }
  std::vector<p::FrameReader> readers(static_cast<std::size_t>(agents_));
  std::vector<epoll_event> events(64);
  p::Command command;
  while (!stopping_) {
    const int n = ::epoll_wait(ep, events.data(), static_cast<int>(events.size()), -1);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    for (int k = 0; k < n && !stopping_; ++k) {
      if (events[static_cast<std::size_t>(k)].data.u32 == kWake) break;
      const int id = static_cast<int>(events[static_cast<std::size_t>(k)].data.u32);
      const auto i = static_cast<std::size_t>(id);
      if (gone_[i]) continue;
      auto& reader = readers[i];
      const int got = reader.fill(ends_[i].read_fd, -1);  // non-blocking: epoll said it is readable
      std::string why;
      if (got == 0) why = "its local link closed (the process ended)";
      else if (got == -1) why = "its local link failed (a read error)";
      const std::uint8_t* data = nullptr;
      std::size_t size = 0;
      while (why.empty() && reader.next(data, size)) {
        try {
          p::decode_answer(data, size, command);
        } catch (const p::MalformedStep& e) {
          why = std::string("its local link failed: ") + e.what();
          break;
        }
        on_command_(id, command);
      }
      if (why.empty() && reader.broken()) why = "its local link failed (an oversized frame)";
      if (why.empty()) continue;
      ::epoll_ctl(ep, EPOLL_CTL_DEL, ends_[i].read_fd, nullptr);
      lose(id, why);
    }
  }
  p::close_fd(ep);
}

p::Written LocalLinkServer::send_sensors(int id, const p::SensorBundle& bundle) {
  const auto i = static_cast<std::size_t>(id);
  std::lock_guard lock(mutex_);
  if (gone_[i] || ends_[i].write_fd < 0) return p::Written::ReaderGone;
  p::encode_sensors(bundle, send_buffer_);
  return p::write_frame(ends_[i].write_fd, send_buffer_);
}

void LocalLinkServer::send_end(int id) {
  const auto i = static_cast<std::size_t>(id);
  std::lock_guard lock(mutex_);
  if (gone_[i] || ends_[i].write_fd < 0) return;
  p::encode_end_of_run(send_buffer_);
  p::write_frame(ends_[i].write_fd, send_buffer_);
}

}  // namespace swarmsweep::server
