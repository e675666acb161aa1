#include "swarmsweep/protocol/local_socket.hpp"

#include "swarmsweep/protocol/step_codec.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <sys/un.h>
#include <unistd.h>

#include <pthread.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstddef>
#include <cstring>
#include <mutex>

namespace swarmsweep::protocol {

namespace {

socklen_t abstract_address(int domain, sockaddr_un& a) {
  std::memset(&a, 0, sizeof a);
  a.sun_family = AF_UNIX;
  const std::string name = local_link_name(domain);
  std::memcpy(a.sun_path + 1, name.data(), name.size());  // sun_path[0] = 0: the abstract namespace
  return static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
}

int new_socket() { return ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0); }

// A write to a pipe whose reader died must fail, not kill the writer with SIGPIPE.
void ignore_sigpipe() { std::signal(SIGPIPE, SIG_IGN); }

constexpr std::size_t kHeader = sizeof(std::uint32_t);

// One datagram with room for up to four fds beside it (SCM_RIGHTS). Built in place: msghdr
// points into it.
struct FdMessage {
  FdMessage(void* data, std::size_t size, std::size_t fds) : iov{data, size} {
    m.msg_iov = &iov;
    m.msg_iovlen = 1;
    m.msg_control = control;
    m.msg_controllen = CMSG_SPACE(fds * sizeof(int));
  }
  FdMessage(const FdMessage&) = delete;
  FdMessage& operator=(const FdMessage&) = delete;
  iovec iov;
  alignas(cmsghdr) char control[CMSG_SPACE(4 * sizeof(int))] = {};
  msghdr m{};
};

}  // namespace

void close_fd(int fd) {
  if (fd >= 0) ::close(fd);
}

void close_ends(LinkEnds& ends) {
  close_fd(ends.read_fd);
  close_fd(ends.write_fd);
  ends = {};
}

std::string local_link_name(int domain) { return "swarmsweep/lockstep/" + std::to_string(domain); }

int listen_local_link(int domain) {
  ignore_sigpipe();
  const int fd = new_socket();
  if (fd < 0) return -1;
  sockaddr_un a;
  const socklen_t len = abstract_address(domain, a);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), len) != 0 || ::listen(fd, 1024) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return -1;
  }
  return fd;
}

LinkEnds join_local_link(int domain, int agent_id) {
  ignore_sigpipe();
  const int sock = new_socket();
  if (sock < 0) return {};
  sockaddr_un a;
  const socklen_t len = abstract_address(domain, a);
  int down[2] = {-1, -1}, up[2] = {-1, -1};  // world -> agent, agent -> world
  bool ok = ::connect(sock, reinterpret_cast<sockaddr*>(&a), len) == 0 && ::pipe2(down, O_CLOEXEC) == 0 &&
            ::pipe2(up, O_CLOEXEC) == 0;
  if (ok) {
    std::vector<std::uint8_t> hello;
    encode_hello(agent_id, hello);
    FdMessage message(hello.data(), hello.size(), 2);
    cmsghdr* c = CMSG_FIRSTHDR(&message.m);
    c->cmsg_level = SOL_SOCKET;
    c->cmsg_type = SCM_RIGHTS;
    c->cmsg_len = CMSG_LEN(2 * sizeof(int));
    const int theirs[2] = {up[0], down[1]};  // the world reads up, writes down
    std::memcpy(CMSG_DATA(c), theirs, sizeof theirs);
    ok = ::sendmsg(sock, &message.m, MSG_NOSIGNAL) == static_cast<ssize_t>(hello.size());
  }
  ::close(sock);  // the hello, with the fds, stays queued for the world
  close_fd(up[0]);
  close_fd(down[1]);
  if (!ok) {
    close_fd(down[0]);
    close_fd(up[1]);
    return {};
  }
  return {down[0], up[1]};
}

bool accept_local_link(int listen_fd, Joiner& joiner) {
  joiner = {};
  const int sock = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
  if (sock < 0) return false;
  ucred cred{};
  socklen_t cred_len = sizeof cred;
  if (::getsockopt(sock, SOL_SOCKET, SO_PEERCRED, &cred, &cred_len) == 0) joiner.peer_uid = static_cast<long>(cred.uid);
  // The agent sends its hello right after connecting; wait a little for it, never forever.
  pollfd p{sock, POLLIN, 0};
  std::uint8_t data[64];
  FdMessage message(data, sizeof data, 4);
  msghdr& m = message.m;
  const ssize_t n = ::poll(&p, 1, 2000) == 1 ? ::recvmsg(sock, &m, MSG_CMSG_CLOEXEC) : -1;
  ::close(sock);
  std::vector<int> fds;
  for (cmsghdr* c = CMSG_FIRSTHDR(&m); n >= 0 && c; c = CMSG_NXTHDR(&m, c)) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_RIGHTS) continue;
    const std::size_t count = (c->cmsg_len - CMSG_LEN(0)) / sizeof(int);
    for (std::size_t i = 0; i < count; ++i) {
      int fd;
      std::memcpy(&fd, CMSG_DATA(c) + i * sizeof(int), sizeof fd);
      fds.push_back(fd);
    }
  }
  int id = -1;
  try {
    if (n > 0 && fds.size() == 2) id = decode_hello(data, static_cast<std::size_t>(n));
  } catch (const MalformedStep&) {
  }
  if (id < 0 || joiner.peer_uid != static_cast<long>(::geteuid())) {
    for (int fd : fds) close_fd(fd);
    return true;
  }
  joiner.id = id;
  joiner.ends = {fds[0], fds[1]};
  // The world never waits on an agent's pipe: a full one is an agent that stopped reading.
  ::fcntl(joiner.ends.write_fd, F_SETFL, ::fcntl(joiner.ends.write_fd, F_GETFL) | O_NONBLOCK);
  ::fcntl(joiner.ends.read_fd, F_SETFL, ::fcntl(joiner.ends.read_fd, F_GETFL) | O_NONBLOCK);
  return true;
}

Written write_frame(int fd, const std::vector<std::uint8_t>& message) {
  const auto length = static_cast<std::uint32_t>(message.size());
  // One writev: whole unless the pipe is full (a frame of up to PIPE_BUF bytes is also atomic).
  iovec iov[2] = {{const_cast<std::uint32_t*>(&length), kHeader},
                  {const_cast<std::uint8_t*>(message.data()), message.size()}};
  for (;;) {
    const ssize_t n = ::writev(fd, iov, 2);
    if (n < 0 && errno == EINTR) continue;
    if (n == static_cast<ssize_t>(kHeader + message.size())) return Written::Whole;
    return n < 0 && errno == EPIPE ? Written::ReaderGone : Written::Failed;
  }
}

namespace {
constexpr int kWakeSignal = SIGUSR2;
void wake_handler(int) {}
void install_wake_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction action {};
    action.sa_handler = wake_handler;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;  // no SA_RESTART: a blocked read returns EINTR
    ::sigaction(kWakeSignal, &action, nullptr);
  });
}
}  // namespace

void interrupt_reads(std::thread& thread, const std::atomic<bool>& done) {
  install_wake_handler();
  while (!done) {
    ::pthread_kill(thread.native_handle(), kWakeSignal);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

int FrameReader::fill_blocking(int fd, const std::atomic<bool>& stop) {
  install_wake_handler();
  if (too_long_) return -1;
  compact();
  for (;;) {
    if (stop) return -3;
    const ssize_t n = ::read(fd, buffer_.data() + tail_, buffer_.size() - tail_);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return -1;
    if (n == 0) return 0;
    tail_ += static_cast<std::size_t>(n);
    return 1;
  }
}

void FrameReader::compact() {
  if (head_ == 0) return;  // keep the partial frame at the front
  std::memmove(buffer_.data(), buffer_.data() + head_, tail_ - head_);
  tail_ -= head_;
  head_ = 0;
}

FrameReader::FrameReader() : buffer_(2 * (kHeader + max_step_message_bytes())) {}

int FrameReader::fill(int fd, int timeout_ms) {
  if (too_long_) return -1;
  compact();
  for (;;) {
    if (timeout_ms >= 0) {
      pollfd p{fd, POLLIN, 0};
      const int ready = ::poll(&p, 1, timeout_ms);
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) return -1;
      if (ready == 0) return -2;
    }
    const ssize_t n = ::read(fd, buffer_.data() + tail_, buffer_.size() - tail_);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno == EAGAIN ? 1 : -1;
    if (n == 0) return 0;
    tail_ += static_cast<std::size_t>(n);
    return 1;
  }
}

bool FrameReader::next(const std::uint8_t*& data, std::size_t& size) {
  if (tail_ - head_ < kHeader) return false;
  std::uint32_t length;
  std::memcpy(&length, buffer_.data() + head_, kHeader);
  if (length > max_step_message_bytes()) {
    too_long_ = true;
    return false;
  }
  if (tail_ - head_ < kHeader + length) return false;
  data = buffer_.data() + head_ + kHeader;
  size = length;
  head_ += kHeader + length;
  return true;
}

}  // namespace swarmsweep::protocol
