// The telemetry the session asks the autopilot for with MAV_CMD_SET_MESSAGE_INTERVAL, never
// relying on its defaults (ArduPilot streams nothing but HEARTBEAT until asked). One request is
// outstanding at a time, because COMMAND_ACK does not say which message it answers. A stream that
// was refused is not asked for again; one that stops arriving is.
#pragma once

#include "swarmsweep/autopilot/telemetry.hpp"
#include "swarmsweep/mavlink/messages.hpp"

#include <spdlog/logger.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarmsweep::autopilot {

struct StreamRate {
  std::uint32_t msgid = 0;
  std::string name;
  double rate_hz = 0;  // 0: not asked for
};

class StreamRequests {
 public:
  StreamRequests(std::vector<StreamRate> wanted, double answer_timeout_s, std::shared_ptr<spdlog::logger> log);

  // The request to send now, if one is due (its target is filled in by the caller).
  std::optional<mavlink::CommandLong> due(const Telemetry& t, SteadyClock::time_point now);
  // A COMMAND_ACK of MAV_CMD_SET_MESSAGE_INTERVAL: the answer to the outstanding request.
  void take_ack(std::uint8_t result, SteadyClock::time_point now);
  // Every stream asked for has been answered (accepted or refused) at least once.
  bool all_answered() const;
  // "ATTITUDE 50 Hz, ALTITUDE refused (2), ..." for the log.
  std::string summary() const;

 private:
  enum class State { Unasked, Asked, Accepted, Refused };
  struct Stream {
    StreamRate rate;
    State state = State::Unasked;
    SteadyClock::time_point since{};    // of the state
    SteadyClock::time_point next_ask{}; // earliest time to ask again
    double backoff_s = 0;               // grows while an accepted stream never arrives
    int attempts = 0;
    std::uint8_t refusal = 0;
    bool seen = false;                  // has arrived since it was accepted
    bool answered = false;              // accepted or refused at least once
  };
  double stale_after_s(const Stream& s) const;

  std::vector<Stream> streams_;
  double answer_timeout_s_;
  std::shared_ptr<spdlog::logger> log_;
  std::optional<std::size_t> outstanding_;
};

}  // namespace swarmsweep::autopilot
