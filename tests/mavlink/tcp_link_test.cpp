// The tcp:// link against a loopback TCP server made here (127.0.0.1 only): it connects on the
// first receive, carries bytes both ways, and reconnects when the server closes the connection.
#include "swarmsweep/mavlink/frame.hpp"
#include "swarmsweep/mavlink/link.hpp"

#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <string>
#include <vector>

namespace swarmsweep::mavlink {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// A listening TCP socket on 127.0.0.1 (an ephemeral port unless one is given).
class LoopbackServer {
 public:
  explicit LoopbackServer(std::uint16_t port = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    const int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = htons(port);
    ok_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0 && ::listen(fd_, 4) == 0;
    socklen_t len = sizeof(addr);
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
  }
  ~LoopbackServer() {
    close_connection();
    ::close(fd_);
  }
  bool ok() const { return ok_; }
  std::uint16_t port() const { return port_; }
  std::string url() const { return "tcp://127.0.0.1:" + std::to_string(port_); }
  bool pending(std::chrono::milliseconds wait) const {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, static_cast<int>(wait.count())) > 0;
  }
  // Accepts the next connection; false if none is pending.
  bool accept() {
    if (!pending(0ms)) return false;
    close_connection();
    conn_ = ::accept(fd_, nullptr, nullptr);
    return conn_ >= 0;
  }
  void write(const std::vector<std::uint8_t>& bytes) const {
    ASSERT_EQ(::send(conn_, bytes.data(), bytes.size(), MSG_NOSIGNAL), static_cast<ssize_t>(bytes.size()));
  }
  // Reads until `n` bytes came or `wait` passed.
  std::vector<std::uint8_t> read(std::size_t n, std::chrono::milliseconds wait) const {
    std::vector<std::uint8_t> got;
    const auto until = Clock::now() + wait;
    std::array<std::uint8_t, 512> chunk{};
    while (got.size() < n && Clock::now() < until) {
      pollfd p{conn_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      const ssize_t k = ::recv(conn_, chunk.data(), chunk.size(), 0);
      if (k <= 0) break;
      got.insert(got.end(), chunk.begin(), chunk.begin() + k);
    }
    return got;
  }
  void close_connection() {
    if (conn_ >= 0) ::close(conn_);
    conn_ = -1;
  }

 private:
  int fd_ = -1, conn_ = -1;
  bool ok_ = false;
  std::uint16_t port_ = 0;
};

// Calls receive() until the server has a connection to accept, or `wait` passed.
bool connect_within(Link& link, LoopbackServer& server, std::chrono::milliseconds wait) {
  std::array<std::uint8_t, 256> buffer{};
  const auto until = Clock::now() + wait;
  while (Clock::now() < until) {
    if (server.accept()) return true;
    link.receive(buffer, 50ms);
  }
  return server.accept();
}

// Receives until `n` bytes came or `wait` passed.
std::vector<std::uint8_t> receive_bytes(Link& link, std::size_t n, std::chrono::milliseconds wait) {
  std::vector<std::uint8_t> got;
  std::array<std::uint8_t, 512> buffer{};
  const auto until = Clock::now() + wait;
  while (got.size() < n && Clock::now() < until) {
    const std::size_t k = link.receive(buffer, 50ms);
    got.insert(got.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(k));
  }
  return got;
}

TEST(TcpLink, ConnectsOnTheFirstReceiveNotWhenOpened) {
  LoopbackServer server;
  ASSERT_TRUE(server.ok());
  auto link = open_link(parse_link_url(server.url()));
  EXPECT_EQ(link->describe(), server.url());
  EXPECT_FALSE(server.pending(100ms)) << "connected when opened";
  EXPECT_TRUE(connect_within(*link, server, 1000ms));
}

TEST(TcpLink, CarriesBytesBothWays) {
  LoopbackServer server;
  ASSERT_TRUE(server.ok());
  auto link = open_link(parse_link_url(server.url()));
  ASSERT_TRUE(connect_within(*link, server, 1000ms));
  EXPECT_FALSE(link->datagrams()) << "a byte stream, not datagrams";
  Encoder autopilot(1, 1);
  const auto hb = autopilot.encode(Heartbeat{});
  server.write(hb);
  EXPECT_EQ(receive_bytes(*link, hb.size(), 2000ms), hb);
  Encoder companion(1, 191);
  const auto cmd = companion.encode(CommandLong{});
  link->send(cmd);
  EXPECT_EQ(server.read(cmd.size(), 2000ms), cmd);
}

TEST(TcpLink, AFrameSplitAcrossReadsArrivesWhole) {
  LoopbackServer server;
  ASSERT_TRUE(server.ok());
  auto link = open_link(parse_link_url(server.url()));
  ASSERT_TRUE(connect_within(*link, server, 1000ms));
  Encoder autopilot(1, 1);
  const auto att = autopilot.encode(Attitude{5, 0.1f, 0.2f, 0.3f, 0, 0, 0});
  server.write({att.begin(), att.begin() + 7});
  const auto head = receive_bytes(*link, 7, 1000ms);
  server.write({att.begin() + 7, att.end()});
  auto all = head;
  const auto rest = receive_bytes(*link, att.size() - head.size(), 1000ms);
  all.insert(all.end(), rest.begin(), rest.end());
  Parser parser;
  int attitudes = 0;
  parser.feed(head, [&](const Frame&) { ++attitudes; });
  EXPECT_EQ(attitudes, 0);
  parser.feed(rest, [&](const Frame& f) { attitudes += as<Attitude>(f).has_value(); });
  EXPECT_EQ(attitudes, 1);
  EXPECT_EQ(all, att);
}

TEST(TcpLink, ReconnectsAfterTheServerClosesTheConnection) {
  LoopbackServer server;
  ASSERT_TRUE(server.ok());
  auto link = open_link(parse_link_url(server.url()));
  ASSERT_TRUE(connect_within(*link, server, 1000ms));
  Encoder autopilot(1, 1);
  server.write(autopilot.encode(Heartbeat{}));
  ASSERT_FALSE(receive_bytes(*link, 1, 1000ms).empty());
  server.close_connection();  // SITL restarted, or a second client took the port over
  const auto closed = Clock::now();
  ASSERT_TRUE(connect_within(*link, server, 4000ms)) << "no new connection within 4 s";
  EXPECT_LT(Clock::now() - closed, 3s);
  const auto hb = autopilot.encode(Heartbeat{});
  server.write(hb);
  EXPECT_EQ(receive_bytes(*link, hb.size(), 2000ms), hb) << "nothing received on the new connection";
  Encoder companion(1, 191);
  const auto cmd = companion.encode(CommandLong{});
  link->send(cmd);
  EXPECT_EQ(server.read(cmd.size(), 2000ms), cmd) << "nothing sent on the new connection";
}

TEST(TcpLink, WaitsForAServerThatIsNotUpYetWithoutSpinning) {
  std::uint16_t port = 0;
  {
    LoopbackServer probe;  // find a free port, then close it
    ASSERT_TRUE(probe.ok());
    port = probe.port();
  }
  auto link = open_link(parse_link_url("tcp://127.0.0.1:" + std::to_string(port)));
  std::array<std::uint8_t, 64> buffer{};
  const auto start = Clock::now();
  int calls = 0;
  while (Clock::now() - start < 400ms) {
    EXPECT_EQ(link->receive(buffer, 50ms), 0u);
    ++calls;
  }
  EXPECT_LE(calls, 10) << "receive returned at once " << calls << " times in 400 ms";
  LoopbackServer server(port);  // the server comes up
  ASSERT_TRUE(server.ok()) << "port " << port << " was taken meanwhile";
  EXPECT_TRUE(connect_within(*link, server, 3000ms));
}

}  // namespace
}  // namespace swarmsweep::mavlink
