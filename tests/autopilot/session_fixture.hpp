// The autopilot session (Session) driven through a fake link: the test plays the autopilot
// (system 1, component 1) by feeding frames made with mavlink::Encoder, and reads back what the
// session sent. tick() takes explicit time points. receive() stamps frames with the real clock,
// so the tests start their time line just after the first frames arrived and keep the checks
// that depend on freshness (readiness: SYS_STATUS within 3 s) within the first second; the long
// waits (time-outs) run with heartbeat_timeout_s and telemetry_max_age_s set out of the way.
#pragma once

#include "swarmsweep/autopilot/session.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>

#include <cstring>
#include <deque>
#include <sstream>

namespace swarmsweep::autopilot::session_testing {

using namespace std::chrono_literals;

// The other end of the fake link: bytes for the session, and what it sent.
struct Wire {
  std::deque<std::vector<std::uint8_t>> to_session;
  std::vector<std::uint8_t> from_session;
};

class FakeLink final : public mavlink::Link {
 public:
  explicit FakeLink(std::shared_ptr<Wire> wire) : wire_(std::move(wire)) {}
  void send(std::span<const std::uint8_t> bytes) override {
    wire_->from_session.insert(wire_->from_session.end(), bytes.begin(), bytes.end());
  }
  std::size_t receive(std::span<std::uint8_t> buffer, std::chrono::milliseconds) override {
    if (wire_->to_session.empty()) return 0;
    auto& chunk = wire_->to_session.front();
    const std::size_t n = std::min(chunk.size(), buffer.size());
    std::memcpy(buffer.data(), chunk.data(), n);
    chunk.erase(chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(n));
    if (chunk.empty()) wire_->to_session.pop_front();
    return n;
  }
  std::string describe() const override { return "fake://autopilot"; }

 private:
  std::shared_ptr<Wire> wire_;
};

constexpr std::uint32_t kPx4Posctl = 3u << 16, kPx4Offboard = 6u << 16, kPx4Land = (4u << 16) | (6u << 24);
constexpr std::uint32_t kArduStabilize = 0, kArduGuided = 4, kArduLand = 9;

class SessionTest : public ::testing::Test {
 protected:
  // A session whose time-outs do not get in the way of a virtual time line far from the real clock.
  static SessionOptions options(const AutopilotProfile& profile) {
    SessionOptions o;
    o.profile = profile;
    o.heartbeat_timeout_s = 1e6;
    o.telemetry_max_age_s = 1e6;
    return o;
  }

  void start(SessionOptions o) {
    autopilot_type_ = o.profile.name == "px4" ? 12 : 3;  // MAV_AUTOPILOT_PX4 / ARDUPILOTMEGA
    log_ = std::make_shared<spdlog::logger>("session", std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text_));
    log_->set_pattern("%l %v");
    log_->set_level(spdlog::level::info);
    session_ = std::make_unique<Session>(std::make_unique<FakeLink>(wire_), std::move(o), log_);
  }

  // On the wire for the session, not read yet.
  template <typename M>
  void queue(const M& message) {
    wire_->to_session.push_back(autopilot_.encode(message));
  }
  template <typename M>
  void feed(const M& message) {
    queue(message);
    session_->receive(0ms);
  }
  mavlink::Heartbeat heartbeat_message(std::uint32_t custom_mode, bool armed = false) const {
    mavlink::Heartbeat hb;
    hb.type = 2;  // quadrotor
    hb.autopilot = autopilot_type_;
    hb.base_mode = static_cast<std::uint8_t>(0x01 | (armed ? 0x80 : 0));
    hb.custom_mode = custom_mode;
    hb.system_status = armed ? 4 : 3;
    return hb;
  }
  void heartbeat(std::uint32_t custom_mode, bool armed = false) { feed(heartbeat_message(custom_mode, armed)); }
  void sys_status(bool prearm_passed) {
    mavlink::SysStatus s;
    s.sensors_present = s.sensors_enabled = mavlink::kSensorPrearmCheck | 0x2F;
    s.sensors_health = (prearm_passed ? mavlink::kSensorPrearmCheck : 0) | 0x2F;
    feed(s);
  }
  void ekf(std::uint16_t flags) {
    mavlink::EkfStatusReport e;
    e.flags = flags;
    feed(e);
  }
  void position(double altitude) {
    mavlink::LocalPositionNed lp;
    lp.z = static_cast<float>(-altitude);
    feed(lp);
  }
  void attitude_and_position(double altitude) {
    feed(mavlink::Attitude{});
    position(altitude);
  }
  void ack(std::uint16_t command, std::uint8_t result) {
    mavlink::CommandAck a;
    a.command = command;
    a.result = result;
    a.target_system = 1;
    a.target_component = 191;
    feed(a);
  }
  void status_text(std::uint8_t severity, const std::string& text) {
    mavlink::StatusText m;
    m.severity = severity;
    std::memcpy(m.text.data(), text.data(), std::min(text.size(), m.text.size()));
    feed(m);
  }

  // The frames the session sent since the last call.
  std::vector<mavlink::Frame> sent() {
    std::vector<mavlink::Frame> frames;
    parser_.feed(wire_->from_session, [&](const mavlink::Frame& f) { frames.push_back(f); });
    wire_->from_session.clear();
    return frames;
  }
  // The COMMAND_LONGs (of `id`, or all but SET_MESSAGE_INTERVAL when 0) sent since the last call.
  std::vector<mavlink::CommandLong> commands(std::uint16_t id = 0) {
    std::vector<mavlink::CommandLong> out;
    for (const auto& f : sent()) {
      if (const auto c = mavlink::as<mavlink::CommandLong>(f)) {
        if (id ? c->command == id : c->command != mavlink::command::kSetMessageInterval) out.push_back(*c);
      }
    }
    return out;
  }

  Phase tick(double s, const protocol::Command* command = nullptr) { return session_->tick(command, at(s)); }
  SteadyClock::time_point at(double s) const { return t0_ + std::chrono::milliseconds(std::llround(s * 1000)); }
  void begin_time_line() { t0_ = SteadyClock::now(); }

  // The autopilot's first heartbeat (in `mode`) starts the time line; then its attitude, position
  // and SYS_STATUS, with the pre-arm checks passed or not.
  void found(std::uint32_t mode, bool prearm_ok) {
    heartbeat(mode);
    begin_time_line();
    EXPECT_EQ(tick(0), Phase::WaitingForReady);
    attitude_and_position(0);
    sys_status(prearm_ok);
  }

  // From the first heartbeat to Flying at takeoff_altitude_m; returns the time of the last tick.
  double fly_px4() {
    found(kPx4Posctl, true);
    EXPECT_EQ(tick(0.1), Phase::Streaming);
    double s = 0.1;
    while (session_->phase() == Phase::Streaming && s < 3) tick(s += 0.1);
    EXPECT_EQ(session_->phase(), Phase::SwitchingMode);
    heartbeat(kPx4Offboard);
    EXPECT_EQ(tick(s += 0.1), Phase::Arming);
    heartbeat(kPx4Offboard, true);
    EXPECT_EQ(tick(s += 0.1), Phase::TakingOff);
    position(1.5);
    EXPECT_EQ(tick(s += 0.1), Phase::Flying);
    sent();
    return s;
  }
  // From the first heartbeat to armed in GUIDED on the ground, taking off (the tick at 0.3 s).
  void arm_ardupilot() {
    found(kArduStabilize, true);
    ekf(mavlink::ekf::kPosHorizAbs);
    EXPECT_EQ(tick(0.1), Phase::SwitchingMode);
    heartbeat(kArduGuided);
    EXPECT_EQ(tick(0.2), Phase::Arming);
    heartbeat(kArduGuided, true);
    EXPECT_EQ(tick(0.3), Phase::TakingOff);
  }
  double fly_ardupilot() {
    arm_ardupilot();
    position(1.5);
    EXPECT_EQ(tick(0.4), Phase::Flying);
    sent();
    return 0.4;
  }

  std::shared_ptr<Wire> wire_ = std::make_shared<Wire>();
  mavlink::Encoder autopilot_{1, 1};
  mavlink::Parser parser_;
  std::ostringstream log_text_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<Session> session_;
  std::uint8_t autopilot_type_ = 12;
  SteadyClock::time_point t0_ = SteadyClock::now();
};

inline protocol::Command forward(double vx, double altitude = 1.5) {
  protocol::Command c;
  c.body_vx = vx;
  c.altitude = altitude;
  return c;
}

}  // namespace swarmsweep::autopilot::session_testing
