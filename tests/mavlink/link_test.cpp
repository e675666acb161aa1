// MAVLink link URLs and the UDP link on loopback.
#include "swarmsweep/mavlink/frame.hpp"
#include "swarmsweep/mavlink/link.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <termios.h>

#include <thread>
#include <vector>

#include <array>

#include <poll.h>
#include <pty.h>
#include <unistd.h>

namespace swarmsweep::mavlink {
namespace {

TEST(LinkUrl, TheThreeForms) {
  const auto listen = parse_link_url("udp://:14540");
  EXPECT_EQ(listen.kind, LinkUrl::Kind::UdpListen);
  EXPECT_EQ(listen.host, "");
  EXPECT_EQ(listen.port, 14540);
  const auto out = parse_link_url("udpout://192.168.1.5:14550");
  EXPECT_EQ(out.kind, LinkUrl::Kind::UdpOut);
  EXPECT_EQ(out.host, "192.168.1.5");
  EXPECT_EQ(out.port, 14550);
  const auto serial = parse_link_url("serial:///dev/ttyUSB0:921600");
  EXPECT_EQ(serial.kind, LinkUrl::Kind::Serial);
  EXPECT_EQ(serial.device, "/dev/ttyUSB0");
  EXPECT_EQ(serial.baud, 921600);
  EXPECT_EQ(parse_link_url("serial:///dev/ttyACM0").baud, 57600);
}

TEST(LinkUrl, TcpNamesAServer) {
  const auto tcp = parse_link_url("tcp://127.0.0.1:5760");
  EXPECT_EQ(tcp.kind, LinkUrl::Kind::Tcp);
  EXPECT_EQ(tcp.host, "127.0.0.1");
  EXPECT_EQ(tcp.port, 5760);
  const auto named = parse_link_url("tcp://sitl.local:5762");
  EXPECT_EQ(named.kind, LinkUrl::Kind::Tcp);
  EXPECT_EQ(named.host, "sitl.local");
  EXPECT_EQ(named.port, 5762);
}

TEST(LinkUrl, BadUrlsSayWhatIsWrong) {
  const auto message = [](const std::string& url) {
    try {
      parse_link_url(url);
    } catch (const LinkError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("tcp://:5760").find("tcp needs a host"), std::string::npos) << message("tcp://:5760");
  EXPECT_NE(message("tcp://localhost").find("no port"), std::string::npos);
  EXPECT_NE(message("tcp://localhost:99999").find("not 1-65535"), std::string::npos);
  EXPECT_NE(message("tcpout://localhost:5760").find("unknown scheme 'tcpout' (udp, udpout, tcp or serial)"),
            std::string::npos)
      << message("tcpout://localhost:5760");
  EXPECT_NE(message("udp://:0").find("not 1-65535"), std::string::npos);
  EXPECT_NE(message("udp://:abc").find("not 1-65535"), std::string::npos);
  EXPECT_NE(message("udpout://:14550").find("needs a host"), std::string::npos);
  EXPECT_NE(message("serial://ttyUSB0").find("expected serial:///dev/NAME"), std::string::npos);
  EXPECT_NE(message("serial:///dev/ttyUSB0:fast").find("not a number"), std::string::npos);
  EXPECT_NE(message("14540").find("expected udp://"), std::string::npos);
  EXPECT_NE(message("14540").find("tcp://HOST:PORT"), std::string::npos) << message("14540");
}

TEST(UdpLink, ListenerAnswersTheConfirmedSenderOnly) {
  auto listener = open_link(parse_link_url("udp://127.0.0.1:14987"));
  auto sender = open_link(parse_link_url("udpout://127.0.0.1:14987"));
  auto stranger = open_link(parse_link_url("udpout://127.0.0.1:14987"));
  Encoder encoder(1, 1);
  const auto hello = encoder.encode(Heartbeat{});
  sender->send(hello);
  std::array<std::uint8_t, 512> buffer{};
  const auto n = listener->receive(buffer, std::chrono::milliseconds(2000));
  ASSERT_EQ(n, hello.size());
  listener->confirm_sender();  // the session found the autopilot's frame in it
  // Any datagram, e.g. garbage from a stranger, does not take the link over.
  const std::array<std::uint8_t, 3> junk{1, 2, 3};
  stranger->send(junk);
  ASSERT_EQ(listener->receive(buffer, std::chrono::milliseconds(2000)), junk.size());
  const auto reply = encoder.encode(Attitude{});
  listener->send(reply);
  const auto m = sender->receive(buffer, std::chrono::milliseconds(2000));
  ASSERT_EQ(m, reply.size());
  Parser parser;
  int attitudes = 0;
  parser.feed({buffer.data(), m}, [&](const Frame& f) { attitudes += as<Attitude>(f).has_value(); });
  EXPECT_EQ(attitudes, 1);
  EXPECT_EQ(stranger->receive(buffer, std::chrono::milliseconds(100)), 0u) << "the stranger got the reply";
  EXPECT_EQ(listener->receive(buffer, std::chrono::milliseconds(10)), 0u);
}

TEST(UdpLink, ListenerSendsNothingBeforeAConfirmedSender) {
  auto listener = open_link(parse_link_url("udp://127.0.0.1:14989"));
  auto stranger = open_link(parse_link_url("udpout://127.0.0.1:14989"));
  std::array<std::uint8_t, 512> buffer{};
  const std::array<std::uint8_t, 3> junk{1, 2, 3};
  stranger->send(junk);
  ASSERT_EQ(listener->receive(buffer, std::chrono::milliseconds(2000)), junk.size());
  listener->send(junk);
  EXPECT_EQ(stranger->receive(buffer, std::chrono::milliseconds(100)), 0u);
}

TEST(UdpLink, APortInUseIsAClearError) {
  auto first = open_link(parse_link_url("udp://127.0.0.1:14988"));
  try {
    open_link(parse_link_url("udp://127.0.0.1:14988"));
    FAIL() << "a second bind succeeded";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind UDP port 14988"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swarmsweep::mavlink

namespace swarmsweep::mavlink {
namespace {

// More than the terminal's buffer holds, read slowly on the other side: nothing is dropped.
TEST(SerialLink, AFullDeviceBufferDelaysWritesWithoutDroppingBytes) {
  int master = -1, slave = -1;
  char name[256] = {};
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  termios raw{};
  ::tcgetattr(master, &raw);
  ::cfmakeraw(&raw);
  ::tcsetattr(master, TCSANOW, &raw);
  auto link = open_link(parse_link_url(std::string("serial://") + name + ":115200"));
  std::vector<std::uint8_t> sent(64 * 1024);
  for (std::size_t i = 0; i < sent.size(); ++i) sent[i] = static_cast<std::uint8_t>(i * 7 + i / 251);
  std::vector<std::uint8_t> got;
  std::thread reader([&] {
    std::array<std::uint8_t, 512> chunk{};
    while (got.size() < sent.size()) {
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 2000) <= 0) break;
      const ssize_t n = ::read(master, chunk.data(), chunk.size());
      if (n <= 0) break;
      got.insert(got.end(), chunk.begin(), chunk.begin() + n);
    }
  });
  for (std::size_t k = 0; k < sent.size(); k += 256) link->send({sent.data() + k, 256});
  reader.join();
  EXPECT_EQ(got.size(), sent.size());
  EXPECT_TRUE(got == sent) << "bytes were lost or reordered";
  ::close(master);
  ::close(slave);
}

// The other end hangs up: receive waits out its timeout instead of returning at once, so the
// agent's loop does not spin.
TEST(SerialLink, AHungUpDeviceDoesNotMakeReceiveSpin) {
  int master = -1, slave = -1;
  char name[256] = {};
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  auto link = open_link(parse_link_url(std::string("serial://") + name + ":115200"));
  ::close(slave);
  ::close(master);
  std::array<std::uint8_t, 64> buffer{};
  const auto start = std::chrono::steady_clock::now();
  int calls = 0;
  while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(300)) {
    EXPECT_EQ(link->receive(buffer, std::chrono::milliseconds(50)), 0u);
    ++calls;
  }
  EXPECT_LE(calls, 8) << "receive returned at once " << calls << " times in 300 ms";
}

TEST(SerialLink, ReadsAndWritesAPseudoTerminal) {
  int master = -1, slave = -1;
  char name[256] = {};
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  auto link = open_link(parse_link_url(std::string("serial://") + name + ":115200"));
  Encoder encoder(1, 1);
  const auto hb = encoder.encode(Heartbeat{});
  ASSERT_EQ(::write(master, hb.data(), hb.size()), static_cast<ssize_t>(hb.size()));
  std::array<std::uint8_t, 256> buffer{};
  std::size_t got = 0;
  for (int i = 0; i < 20 && got < hb.size(); ++i) {
    got += link->receive({buffer.data() + got, buffer.size() - got}, std::chrono::milliseconds(100));
  }
  ASSERT_EQ(got, hb.size());
  EXPECT_TRUE(std::equal(hb.begin(), hb.end(), buffer.begin()));
  const auto att = encoder.encode(Attitude{});
  link->send(att);
  std::array<std::uint8_t, 256> back{};
  std::size_t n = 0;
  for (int i = 0; i < 20 && n < att.size(); ++i) {
    pollfd p{master, POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) n += static_cast<std::size_t>(::read(master, back.data() + n, back.size() - n));
  }
  ASSERT_EQ(n, att.size());
  EXPECT_TRUE(std::equal(att.begin(), att.end(), back.begin()));
  ::close(slave);
  ::close(master);
}

TEST(SerialLink, AMissingDeviceIsAClearError) {
  try {
    open_link(parse_link_url("serial:///dev/swarmsweep-no-such-tty:57600"));
    FAIL() << "opened a missing device";
  } catch (const LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open /dev/swarmsweep-no-such-tty"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swarmsweep::mavlink
