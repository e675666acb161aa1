#include "swarmsweep/mavlink/link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <map>
#include <optional>
#include <thread>

namespace swarmsweep::mavlink {

namespace {

std::optional<long> number(const std::string& s) {
  long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
  return v;
}

std::uint16_t port_of(const std::string& url, const std::string& text) {
  const auto p = number(text);
  if (!p || *p < 1 || *p > 65535) throw LinkError("MAVLink URL '" + url + "': port '" + text + "' is not 1-65535");
  return static_cast<std::uint16_t>(*p);
}

std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

sockaddr_in resolve(const std::string& host, std::uint16_t port) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &found) != 0 || !found) {
    throw LinkError("MAVLink link: cannot resolve host '" + host + "'");
  }
  sockaddr_in addr = *reinterpret_cast<const sockaddr_in*>(found->ai_addr);
  freeaddrinfo(found);
  addr.sin_port = htons(port);
  return addr;
}

std::size_t wait_and_read(int fd, std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout, sockaddr_in* from) {
  pollfd p{fd, POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready <= 0) return 0;
  ssize_t n;
  if (from) {
    socklen_t len = sizeof(*from);
    n = ::recvfrom(fd, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(from), &len);
  } else {
    n = ::read(fd, buffer.data(), buffer.size());
  }
  if (n > 0) return static_cast<std::size_t>(n);
  // A hung-up or failed device polls ready for ever: wait the timeout out instead of spinning.
  if (n == 0 || (errno != EAGAIN && errno != EINTR)) std::this_thread::sleep_for(timeout);
  return 0;
}

// Writes all of `bytes` to a non-blocking descriptor, waiting for room up to 100 ms in all rather
// than dropping the rest of a frame; false if the descriptor failed. A socket is written with
// MSG_NOSIGNAL, so that a peer that hung up gives an error instead of SIGPIPE.
bool write_all(int fd, std::span<const std::uint8_t> bytes, bool socket) {
  std::size_t done = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  while (done < bytes.size()) {
    const ssize_t m = socket ? ::send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL)
                             : ::write(fd, bytes.data() + done, bytes.size() - done);
    if (m > 0) {
      done += static_cast<std::size_t>(m);
      continue;
    }
    if (m < 0 && errno != EAGAIN && errno != EINTR) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(give_up - std::chrono::steady_clock::now());
    if (left.count() <= 0) return true;
    pollfd p{fd, POLLOUT, 0};
    ::poll(&p, 1, static_cast<int>(left.count()));
  }
  return true;
}

class UdpLink final : public Link {
 public:
  explicit UdpLink(const LinkUrl& url) : url_(url) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) throw LinkError(system_error("MAVLink link: socket"));
    sockaddr_in local{};
    local.sin_family = AF_INET;
    if (url.kind == LinkUrl::Kind::UdpListen) {
      local = url.host.empty() ? local : resolve(url.host, url.port);
      local.sin_port = htons(url.port);
    } else {
      peer_ = resolve(url.host, url.port);
    }
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
      const std::string why = system_error("MAVLink link: cannot bind UDP port " + std::to_string(url.port));
      ::close(fd_);
      throw LinkError(why);
    }
  }
  ~UdpLink() override { ::close(fd_); }

  void send(std::span<const std::uint8_t> bytes) override {
    if (!peer_) return;  // listening and nobody has spoken yet
    ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&*peer_), sizeof(*peer_));
  }
  std::size_t receive(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
    sockaddr_in from{};
    const std::size_t n = wait_and_read(fd_, buffer, timeout, &from);
    if (n > 0) last_sender_ = from;
    return n;
  }
  void confirm_sender() override {
    if (url_.kind == LinkUrl::Kind::UdpListen && last_sender_) peer_ = last_sender_;
  }
  bool datagrams() const override { return true; }
  std::string describe() const override {
    return (url_.kind == LinkUrl::Kind::UdpListen ? "udp://" : "udpout://") + url_.host + ":" + std::to_string(url_.port);
  }

 private:
  LinkUrl url_;
  int fd_ = -1;
  std::optional<sockaddr_in> peer_;
  std::optional<sockaddr_in> last_sender_;
};

speed_t baud_constant(int baud) {
  static const std::map<int, speed_t> kBauds{{9600, B9600},     {19200, B19200},   {38400, B38400},
                                             {57600, B57600},   {115200, B115200}, {230400, B230400},
                                             {460800, B460800}, {921600, B921600}, {1500000, B1500000}};
  const auto it = kBauds.find(baud);
  if (it == kBauds.end()) throw LinkError("MAVLink link: unsupported baud rate " + std::to_string(baud));
  return it->second;
}

class SerialLink final : public Link {
 public:
  explicit SerialLink(const LinkUrl& url) : url_(url) {
    const speed_t speed = baud_constant(url.baud);
    fd_ = ::open(url.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0) throw LinkError(system_error("MAVLink link: cannot open " + url.device));
    termios tio{};
    if (::tcgetattr(fd_, &tio) == 0) {
      ::cfmakeraw(&tio);
      ::cfsetispeed(&tio, speed);
      ::cfsetospeed(&tio, speed);
      tio.c_cflag |= CLOCAL | CREAD;
      ::tcsetattr(fd_, TCSANOW, &tio);
    }  // not a terminal (a pipe or a pty in tests): use it as it is
  }
  ~SerialLink() override { ::close(fd_); }
  void send(std::span<const std::uint8_t> bytes) override { write_all(fd_, bytes, false); }
  std::size_t receive(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
    return wait_and_read(fd_, buffer, timeout, nullptr);
  }
  std::string describe() const override { return "serial://" + url_.device + ":" + std::to_string(url_.baud); }

 private:
  LinkUrl url_;
  int fd_ = -1;
};

// A TCP client that connects without blocking the control loop: it tries again at most once a
// second until the server answers, and after the server closes the connection.
class TcpLink final : public Link {
 public:
  explicit TcpLink(const LinkUrl& url) : url_(url), peer_(resolve(url.host, url.port)) {}
  ~TcpLink() override { disconnect(); }

  void send(std::span<const std::uint8_t> bytes) override {
    if (connected_ && !write_all(fd_, bytes, true)) disconnect();
  }
  std::size_t receive(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
    if (!connected_ && !try_connect(timeout)) return 0;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return 0;
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
    if (n > 0) return static_cast<std::size_t>(n);
    if (n == 0 || (errno != EAGAIN && errno != EINTR)) disconnect();
    return 0;
  }
  std::string describe() const override { return "tcp://" + url_.host + ":" + std::to_string(url_.port); }

 private:
  bool try_connect(std::chrono::milliseconds timeout) {
    const auto now = std::chrono::steady_clock::now();
    if (fd_ < 0) {
      if (now < next_attempt_) {
        std::this_thread::sleep_for(std::min(timeout, std::chrono::duration_cast<std::chrono::milliseconds>(next_attempt_ - now)));
        return false;
      }
      next_attempt_ = now + std::chrono::seconds(1);
      fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
      if (fd_ < 0) return false;
      const int one = 1;
      ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
      if (::connect(fd_, reinterpret_cast<const sockaddr*>(&peer_), sizeof(peer_)) == 0) return connected_ = true;
      if (errno != EINPROGRESS) {
        disconnect();
        return false;
      }
    }
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
    int error = 0;
    socklen_t len = sizeof(error);
    ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &error, &len);
    if (error != 0) {
      disconnect();
      return false;
    }
    return connected_ = true;
  }
  void disconnect() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    connected_ = false;
  }

  LinkUrl url_;
  sockaddr_in peer_;
  int fd_ = -1;
  bool connected_ = false;
  std::chrono::steady_clock::time_point next_attempt_{};
};

}  // namespace

LinkUrl parse_link_url(const std::string& url) {
  LinkUrl out;
  const auto scheme_end = url.find("://");
  if (scheme_end == std::string::npos) {
    throw LinkError("MAVLink URL '" + url + "': expected udp://[HOST]:PORT, udpout://HOST:PORT, tcp://HOST:PORT or serial:///dev/X[:BAUD]");
  }
  const std::string scheme = url.substr(0, scheme_end), rest = url.substr(scheme_end + 3);
  if (scheme == "udp" || scheme == "udpout" || scheme == "tcp") {
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos) throw LinkError("MAVLink URL '" + url + "': no port");
    out.kind = scheme == "udp" ? LinkUrl::Kind::UdpListen : scheme == "tcp" ? LinkUrl::Kind::Tcp : LinkUrl::Kind::UdpOut;
    out.host = rest.substr(0, colon);
    out.port = port_of(url, rest.substr(colon + 1));
    if (out.kind != LinkUrl::Kind::UdpListen && out.host.empty()) {
      throw LinkError("MAVLink URL '" + url + "': " + scheme + " needs a host");
    }
    return out;
  }
  if (scheme == "serial") {
    out.kind = LinkUrl::Kind::Serial;
    out.device = rest;
    const auto colon = rest.rfind(':');
    if (colon != std::string::npos) {
      const auto baud = number(rest.substr(colon + 1));
      if (!baud || *baud <= 0) throw LinkError("MAVLink URL '" + url + "': baud '" + rest.substr(colon + 1) + "' is not a number");
      out.device = rest.substr(0, colon);
      out.baud = static_cast<int>(*baud);
    }
    if (out.device.empty() || out.device[0] != '/') throw LinkError("MAVLink URL '" + url + "': expected serial:///dev/NAME[:BAUD]");
    return out;
  }
  throw LinkError("MAVLink URL '" + url + "': unknown scheme '" + scheme + "' (udp, udpout, tcp or serial)");
}

std::unique_ptr<Link> open_link(const LinkUrl& url) {
  if (url.kind == LinkUrl::Kind::Serial) return std::make_unique<SerialLink>(url);
  if (url.kind == LinkUrl::Kind::Tcp) return std::make_unique<TcpLink>(url);
  return std::make_unique<UdpLink>(url);
}

}  // namespace swarmsweep::mavlink
