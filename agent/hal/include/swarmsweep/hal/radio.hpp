#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace swarmsweep::hal {

using Payload = std::vector<std::uint8_t>;

struct RadioMessage {
  int sender = 0;
  Payload payload;
  std::optional<Eigen::Vector3d> sender_position;  // body frame, when the radio can tell
};

// Range-limited broadcast. What is sent in one step is received at the start of the next.
class Radio {
 public:
  virtual ~Radio() = default;
  virtual void broadcast(const Payload& payload, double range_m) = 0;
  virtual const std::vector<RadioMessage>& received() const = 0;
  virtual bool reports_sender_position() const = 0;
  virtual std::size_t max_payload_bytes() const = 0;
};

}  // namespace swarmsweep::hal
