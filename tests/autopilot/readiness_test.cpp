// Whether the autopilot is ready to take control (assess_readiness), on explicit time points.
#include "swarmsweep/autopilot/readiness.hpp"

#include <gtest/gtest.h>

namespace swarmsweep::autopilot {
namespace {

using namespace std::chrono_literals;

const SteadyClock::time_point kNow = SteadyClock::time_point{} + 1000s;
constexpr double kMaxAge = 0.5;

mavlink::SysStatus prearm_passed() {
  mavlink::SysStatus s;
  s.sensors_present = s.sensors_enabled = mavlink::kSensorPrearmCheck | 0x3F;
  s.sensors_health = mavlink::kSensorPrearmCheck | 0x3F;
  return s;
}

mavlink::EkfStatusReport ekf(std::uint16_t flags) {
  mavlink::EkfStatusReport e;
  e.flags = flags;
  return e;
}

// Everything a PX4 vehicle needs, just arrived.
Telemetry px4_ready() {
  Telemetry t;
  t.attitude = {mavlink::Attitude{}, kNow};
  mavlink::LocalPositionNed lp;
  lp.z = -0.05f;
  t.local_position = {lp, kNow};
  t.sys_status = {prearm_passed(), kNow};
  return t;
}

Telemetry ardupilot_ready() {
  Telemetry t = px4_ready();
  t.ekf_status = {ekf(mavlink::ekf::kPosHorizAbs | 0x0F), kNow};
  return t;
}

TEST(Readiness, Px4IsReadyWithFreshAttitudeAltitudeAndPassedPrearmChecks) {
  const auto r = assess_readiness(px4_ready(), px4_profile(), kNow, kMaxAge);
  EXPECT_TRUE(r.ready) << r.waiting_for;
  EXPECT_EQ(r.waiting_for, "");
}

TEST(Readiness, NothingYetNamesEverythingMissing) {
  const auto r = assess_readiness(Telemetry{}, px4_profile(), kNow, kMaxAge);
  EXPECT_FALSE(r.ready);
  EXPECT_EQ(r.waiting_for, "attitude telemetry, altitude telemetry, SYS_STATUS");
}

TEST(Readiness, EachMissingMessageIsNamed) {
  Telemetry no_attitude = px4_ready();
  no_attitude.attitude = {};
  auto r = assess_readiness(no_attitude, px4_profile(), kNow, kMaxAge);
  EXPECT_FALSE(r.ready);
  EXPECT_EQ(r.waiting_for, "attitude telemetry");

  Telemetry no_altitude = px4_ready();
  no_altitude.local_position = {};
  r = assess_readiness(no_altitude, px4_profile(), kNow, kMaxAge);
  EXPECT_FALSE(r.ready);
  EXPECT_EQ(r.waiting_for, "altitude telemetry");

  Telemetry no_status = px4_ready();
  no_status.sys_status = {};
  r = assess_readiness(no_status, px4_profile(), kNow, kMaxAge);
  EXPECT_FALSE(r.ready);
  EXPECT_EQ(r.waiting_for, "SYS_STATUS");
}

TEST(Readiness, AnyAltitudeSourceWillDo) {
  Telemetry t = px4_ready();
  t.local_position = {};
  mavlink::Altitude a;
  a.altitude_relative = 0.1f;
  t.altitude = {a, kNow};
  EXPECT_TRUE(assess_readiness(t, px4_profile(), kNow, kMaxAge).ready);
}

TEST(Readiness, NotReadyWhileTheHealthLacksThePrearmBit) {
  Telemetry t = px4_ready();
  t.sys_status.message.sensors_health = 0x3F;  // present and enabled say pre-arm; health says failing
  const auto r = assess_readiness(t, px4_profile(), kNow, kMaxAge);
  EXPECT_FALSE(r.ready);
  EXPECT_EQ(r.waiting_for, "pre-arm checks to pass");
  t.sys_status.message.sensors_health = mavlink::kSensorPrearmCheck;  // only that bit
  EXPECT_TRUE(assess_readiness(t, px4_profile(), kNow, kMaxAge).ready);
}

TEST(Readiness, StaleMessagesCountAsMissing) {
  Telemetry t = px4_ready();
  t.attitude.at = kNow - 600ms;  // older than max_age_s
  auto r = assess_readiness(t, px4_profile(), kNow, kMaxAge);
  EXPECT_FALSE(r.ready);
  EXPECT_EQ(r.waiting_for, "attitude telemetry");

  t = px4_ready();
  t.local_position.at = kNow - 600ms;
  r = assess_readiness(t, px4_profile(), kNow, kMaxAge);
  EXPECT_EQ(r.waiting_for, "altitude telemetry");

  t = px4_ready();
  t.sys_status.at = kNow - 2900ms;  // status reports may be a few seconds old
  EXPECT_TRUE(assess_readiness(t, px4_profile(), kNow, kMaxAge).ready);
  t.sys_status.at = kNow - 3100ms;
  r = assess_readiness(t, px4_profile(), kNow, kMaxAge);
  EXPECT_FALSE(r.ready);
  EXPECT_EQ(r.waiting_for, "SYS_STATUS");
}

TEST(Readiness, Px4DoesNotNeedTheEkfReport) {
  Telemetry t = px4_ready();
  t.ekf_status = {ekf(mavlink::ekf::kConstPosMode), kNow};  // even a bad one
  EXPECT_TRUE(assess_readiness(t, px4_profile(), kNow, kMaxAge).ready);
}

TEST(Readiness, ArduPilotAlsoNeedsTheEkfReport) {
  Telemetry t = px4_ready();
  const auto r = assess_readiness(t, ardupilot_profile(), kNow, kMaxAge);
  EXPECT_FALSE(r.ready);
  EXPECT_EQ(r.waiting_for, "EKF_STATUS_REPORT, an absolute position estimate (EKF)");
  EXPECT_TRUE(assess_readiness(ardupilot_ready(), ardupilot_profile(), kNow, kMaxAge).ready);
}

TEST(Readiness, ArduPilotNeedsAnAbsoluteHorizontalPositionOrItsPrediction) {
  for (const std::uint16_t flags : {std::uint16_t{0x10}, std::uint16_t{0x200}, std::uint16_t{0x210}, std::uint16_t{0x3FF & ~0x80}}) {
    Telemetry t = px4_ready();
    t.ekf_status = {ekf(flags), kNow};
    EXPECT_TRUE(assess_readiness(t, ardupilot_profile(), kNow, kMaxAge).ready) << std::hex << flags;
  }
  // Attitude, velocity, relative position and vertical flags, but no absolute horizontal position.
  for (const std::uint16_t flags : {std::uint16_t{0}, std::uint16_t{0x0F}, std::uint16_t{0x2F}, std::uint16_t{0x400}}) {
    Telemetry t = px4_ready();
    t.ekf_status = {ekf(flags), kNow};
    const auto r = assess_readiness(t, ardupilot_profile(), kNow, kMaxAge);
    EXPECT_FALSE(r.ready) << std::hex << flags;
    EXPECT_EQ(r.waiting_for, "an absolute position estimate (EKF)") << std::hex << flags;
  }
}

TEST(Readiness, ArduPilotInConstantPositionModeIsNotReady) {
  for (const std::uint16_t flags : {std::uint16_t{0x10 | 0x80}, std::uint16_t{0x200 | 0x80}, std::uint16_t{0x3FF}}) {
    Telemetry t = px4_ready();
    t.ekf_status = {ekf(flags), kNow};
    const auto r = assess_readiness(t, ardupilot_profile(), kNow, kMaxAge);
    EXPECT_FALSE(r.ready) << std::hex << flags;
    EXPECT_EQ(r.waiting_for, "an absolute position estimate (EKF)");
  }
}

TEST(Readiness, AStaleEkfReportCountsAsMissing) {
  Telemetry t = ardupilot_ready();
  t.ekf_status.at = kNow - 3100ms;
  const auto r = assess_readiness(t, ardupilot_profile(), kNow, kMaxAge);
  EXPECT_FALSE(r.ready);
  EXPECT_EQ(r.waiting_for, "EKF_STATUS_REPORT");
}

TEST(Readiness, EverythingMissingIsListedTogether) {
  Telemetry t = ardupilot_ready();
  t.attitude = {};
  t.sys_status.message.sensors_health = 0;
  t.ekf_status.message.flags = mavlink::ekf::kConstPosMode;
  const auto r = assess_readiness(t, ardupilot_profile(), kNow, kMaxAge);
  EXPECT_FALSE(r.ready);
  EXPECT_EQ(r.waiting_for, "attitude telemetry, pre-arm checks to pass, an absolute position estimate (EKF)");
}

TEST(Readiness, TheMessagesArriveThroughTelemetryTake) {
  Telemetry t;
  const auto frame = [](auto message) {
    mavlink::Frame f;
    f.sysid = 1;
    f.compid = 1;
    f.msgid = decltype(message)::kId;
    f.payload = mavlink::pack(message);
    return f;
  };
  mavlink::Heartbeat hb;
  hb.autopilot = 3;  // ArduPilot
  t.take(frame(hb), kNow);
  t.take(frame(mavlink::Attitude{}), kNow);
  t.take(frame(mavlink::LocalPositionNed{}), kNow);
  t.take(frame(prearm_passed()), kNow);
  EXPECT_FALSE(assess_readiness(t, ardupilot_profile(), kNow, kMaxAge).ready);
  t.take(frame(ekf(mavlink::ekf::kPredPosHorizAbs)), kNow);
  EXPECT_TRUE(assess_readiness(t, ardupilot_profile(), kNow, kMaxAge).ready);
  EXPECT_EQ(t.last_seen.at(mavlink::SysStatus::kId), kNow);
  EXPECT_EQ(t.last_seen.at(mavlink::EkfStatusReport::kId), kNow);
}

}  // namespace
}  // namespace swarmsweep::autopilot
