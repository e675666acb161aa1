#include "swarmsweep/autopilot/streams.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>

namespace swarmsweep::autopilot {

namespace {
double seconds(SteadyClock::duration d) { return std::chrono::duration<double>(d).count(); }
SteadyClock::duration after(double s) {
  return std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
}
constexpr double kMaxBackoffS = 30;
}  // namespace

StreamRequests::StreamRequests(std::vector<StreamRate> wanted, double answer_timeout_s, std::shared_ptr<spdlog::logger> log)
    : answer_timeout_s_(answer_timeout_s), log_(std::move(log)) {
  for (auto& w : wanted) {
    if (w.rate_hz > 0) streams_.push_back({std::move(w)});
  }
}

// A stream counts as stopped when five of its intervals, and at least two seconds, pass without it.
double StreamRequests::stale_after_s(const Stream& s) const { return std::max(2.0, 5.0 / s.rate.rate_hz); }

std::optional<mavlink::CommandLong> StreamRequests::due(const Telemetry& t, SteadyClock::time_point now) {
  if (outstanding_) {
    auto& s = streams_[*outstanding_];
    if (seconds(now - s.since) < answer_timeout_s_) return std::nullopt;
    log_->warn("autopilot did not answer the request for {} ({} attempts): asking again", s.rate.name, s.attempts);
    s.state = State::Unasked;
    outstanding_.reset();
  }
  for (std::size_t i = 0; i < streams_.size(); ++i) {
    auto& s = streams_[i];
    if (s.state == State::Accepted) {
      const auto last = t.last_seen.find(s.rate.msgid);
      const bool arrived_since = last != t.last_seen.end() && last->second >= s.since;
      if (arrived_since && !s.seen) {
        s.seen = true;
        s.backoff_s = 0;
        s.next_ask = now;  // from now on it counts as stopped after stale_after_s, not after a backoff
      }
      const auto last_at = arrived_since ? last->second : s.since;
      if (seconds(now - last_at) < stale_after_s(s) || now < s.next_ask) continue;
      if (s.seen) {
        log_->warn("autopilot stream {} stopped ({:.1f} s without it): asking again", s.rate.name, seconds(now - last_at));
      } else {
        // Accepted but never sent, e.g. a rangefinder the vehicle does not have: ask rarely.
        s.backoff_s = std::min(kMaxBackoffS, std::max(2 * s.backoff_s, stale_after_s(s)));
        if (s.attempts == 1) log_->info("autopilot accepted {} but does not send it yet", s.rate.name);
      }
    } else if (s.state != State::Unasked || now < s.next_ask) {
      continue;
    }
    mavlink::CommandLong c;
    c.command = mavlink::command::kSetMessageInterval;
    c.param[0] = static_cast<float>(s.rate.msgid);
    c.param[1] = static_cast<float>(std::round(1e6 / s.rate.rate_hz));
    s.state = State::Asked;
    s.since = now;
    s.next_ask = now + after(s.backoff_s);
    ++s.attempts;
    outstanding_ = i;
    return c;
  }
  return std::nullopt;
}

void StreamRequests::take_ack(std::uint8_t result, SteadyClock::time_point now) {
  if (!outstanding_) return;
  auto& s = streams_[*outstanding_];
  outstanding_.reset();
  if (result != mavlink::kResultInProgress && result != mavlink::kResultTemporarilyRejected) s.answered = true;
  if (result == mavlink::kResultAccepted) {
    s.state = State::Accepted;
    s.since = now;
    s.seen = false;
    return;
  }
  if (result == mavlink::kResultInProgress || result == mavlink::kResultTemporarilyRejected) {
    s.state = State::Unasked;
    s.next_ask = now + after(1.0);
    return;
  }
  s.state = State::Refused;
  s.refusal = result;
  log_->info("autopilot refused the stream {} (result {}): not used", s.rate.name, result);
}

bool StreamRequests::all_answered() const {
  return std::all_of(streams_.begin(), streams_.end(), [](const Stream& s) { return s.answered; });
}

std::string StreamRequests::summary() const {
  std::string out;
  for (const auto& s : streams_) {
    if (!out.empty()) out += ", ";
    out += s.rate.name + " ";
    switch (s.state) {
      case State::Accepted: out += fmt::format("{:g} Hz", s.rate.rate_hz); break;
      case State::Refused: out += "refused (" + std::to_string(s.refusal) + ")"; break;
      default: out += "unanswered";
    }
  }
  return out;
}

}  // namespace swarmsweep::autopilot
