// The byte link to an autopilot, named by a URL as MAVSDK users write it:
//   udp://[HOST]:PORT      listen on PORT (HOST default: all interfaces); answer the autopilot,
//                          i.e. the sender of the last datagram that held one of its frames
//   udpout://HOST:PORT     send to HOST:PORT, from an ephemeral port; receive the replies
//   tcp://HOST:PORT        connect to a TCP server (ArduPilot SITL's SERIAL0 is tcp 5760);
//                          reconnects when the server is not up yet or closes the connection
//   serial:///dev/ttyX[:BAUD]  a serial device, raw, 8N1 (BAUD default 57600)
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

namespace swarmsweep::mavlink {

struct LinkUrl {
  enum class Kind { UdpListen, UdpOut, Tcp, Serial } kind = Kind::UdpListen;
  std::string host;  // udp: address to bind (empty = any); udpout, tcp: destination
  std::uint16_t port = 0;
  std::string device;  // serial
  int baud = 57600;
};

struct LinkError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws LinkError with a one-line explanation for a URL it cannot use.
LinkUrl parse_link_url(const std::string& url);

class Link {
 public:
  virtual ~Link() = default;
  virtual void send(std::span<const std::uint8_t> bytes) = 0;
  // Reads what has arrived, waiting up to `timeout`; 0 bytes when nothing came.
  virtual std::size_t receive(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) = 0;
  // The bytes of the last receive() held a valid frame of the autopilot's: answer their sender.
  // (Only udp:// has a choice; any datagram may come from anyone, so it waits for this.)
  virtual void confirm_sender() {}
  // Each receive() returns whole datagrams, so a frame never continues in the next one.
  virtual bool datagrams() const { return false; }
  virtual std::string describe() const = 0;
};

std::unique_ptr<Link> open_link(const LinkUrl& url);

}  // namespace swarmsweep::mavlink
