#include "swarmsweep/protocol/local_socket.hpp"

#include "swarmsweep/protocol/step_codec.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>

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

}  // namespace

std::string local_link_name(int domain) { return "swarmsweep/lockstep/" + std::to_string(domain); }

int listen_local_link(int domain) {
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

int connect_local_link(int domain) {
  const int fd = new_socket();
  if (fd < 0) return -1;
  sockaddr_un a;
  const socklen_t len = abstract_address(domain, a);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), len) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return -1;
  }
  return fd;
}

long peer_uid(int fd) {
  ucred cred{};
  socklen_t len = sizeof cred;
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0) return -1;
  return static_cast<long>(cred.uid);
}

bool send_packet(int fd, const std::vector<std::uint8_t>& bytes) {
  for (;;) {
    const ssize_t n = ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(bytes.size())) return true;
    if (n < 0 && errno == EINTR) continue;
    return false;
  }
}

int receive_packet(int fd, std::vector<std::uint8_t>& buffer, std::size_t& size, int timeout_ms) {
  size = 0;
  const std::size_t room = max_step_message_bytes() + 1;  // one more: a longer message is an error
  if (buffer.size() < room) buffer.resize(room);
  for (;;) {
    if (timeout_ms >= 0) {
      pollfd p{fd, POLLIN, 0};
      const int ready = ::poll(&p, 1, timeout_ms);
      if (ready == 0) return -2;
      if (ready < 0) {
        if (errno == EINTR) continue;
        return -1;
      }
    }
    const ssize_t n = ::recv(fd, buffer.data(), room, MSG_TRUNC);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno == ECONNRESET ? 0 : -1;
    if (n == 0) return 0;
    if (static_cast<std::size_t>(n) >= room) return -1;
    size = static_cast<std::size_t>(n);
    return 1;
  }
}

void shutdown_socket(int fd) {
  if (fd >= 0) ::shutdown(fd, SHUT_RDWR);
}

void close_socket(int fd) {
  if (fd >= 0) ::close(fd);
}

}  // namespace swarmsweep::protocol
