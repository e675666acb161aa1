// The autopilot session's phases up to flying and after, through the fake link of
// session_fixture.hpp.
#include "session_fixture.hpp"

namespace swarmsweep::autopilot {
namespace {

using namespace session_testing;
using namespace std::chrono_literals;

TEST_F(SessionTest, WithoutAHeartbeatItFailsAfterConnectTimeout) {
  const auto before = SteadyClock::now();
  start(options(px4_profile()));  // connect_timeout_s 60
  EXPECT_EQ(session_->tick(nullptr, before + 59s), Phase::WaitingForAutopilot);
  EXPECT_FALSE(session_->finished());
  EXPECT_EQ(session_->tick(nullptr, SteadyClock::now() + 61s), Phase::Failed);
  EXPECT_TRUE(session_->finished());
  EXPECT_NE(session_->failure().find("vehicle.connect_timeout_s = 60 s"), std::string::npos) << session_->failure();
  EXPECT_NE(session_->failure().find("fake://autopilot"), std::string::npos) << session_->failure();
  EXPECT_TRUE(commands().empty()) << "commanded an autopilot it never heard";
}

// The control loop calls receive_until(next step); when it runs late, `next` has passed already.
TEST_F(SessionTest, ALateLoopStillTakesWhatArrivedBeforeItsTick) {
  start(options(px4_profile()));
  queue(heartbeat_message(kPx4Posctl));
  queue(mavlink::Attitude{});
  const auto before = SteadyClock::now();
  session_->receive_until(before - 1s);
  EXPECT_TRUE(wire_->to_session.empty()) << "frames left unread by a late loop";
  ASSERT_TRUE(session_->telemetry().heartbeat.at.has_value()) << "a late loop would take its own stall for a lost heartbeat";
  EXPECT_GE(*session_->telemetry().heartbeat.at, before);
}

TEST_F(SessionTest, ReceiveUntilReturnsNoSoonerThanItsTimePoint) {
  start(options(px4_profile()));
  const auto until = SteadyClock::now() + 60ms;
  session_->receive_until(until);
  EXPECT_GE(SteadyClock::now(), until);
}

TEST_F(SessionTest, ItSendsItsOwnHeartbeatOnceASecond) {
  start(options(px4_profile()));
  begin_time_line();
  for (double s = 0; s < 2.95; s += 0.1) tick(s);
  int heartbeats = 0;
  for (const auto& f : sent()) {
    if (const auto hb = mavlink::as<mavlink::Heartbeat>(f)) {
      ++heartbeats;
      EXPECT_EQ(f.sysid, 1);
      EXPECT_EQ(f.compid, 191);
      EXPECT_EQ(hb->autopilot, 8);  // MAV_AUTOPILOT_INVALID: not an autopilot
    }
  }
  EXPECT_EQ(heartbeats, 3);
}

TEST_F(SessionTest, ItAsksForTheStreamsOneAtATimeOnceTheAutopilotIsFound) {
  auto o = options(px4_profile());
  o.streams = {{mavlink::Attitude::kId, "ATTITUDE", 50},
               {mavlink::DistanceSensor::kId, "DISTANCE_SENSOR", 0},
               {mavlink::SysStatus::kId, "SYS_STATUS", 2}};
  start(o);
  begin_time_line();
  tick(0);
  EXPECT_TRUE(commands(mavlink::command::kSetMessageInterval).empty()) << "asked before the autopilot was found";
  heartbeat(kPx4Posctl);
  tick(0.1);
  auto asked = commands(mavlink::command::kSetMessageInterval);
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].param[0], 30.0f);
  EXPECT_EQ(asked[0].param[1], 20000.0f);
  EXPECT_EQ(asked[0].target_system, 1);
  EXPECT_EQ(asked[0].target_component, 1);
  tick(0.2);
  EXPECT_TRUE(commands(mavlink::command::kSetMessageInterval).empty()) << "a second request before the first ACK";
  ack(mavlink::command::kSetMessageInterval, mavlink::kResultAccepted);
  tick(0.3);
  asked = commands(mavlink::command::kSetMessageInterval);
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].param[0], 1.0f);
  EXPECT_EQ(asked[0].param[1], 500000.0f);
  ack(mavlink::command::kSetMessageInterval, mavlink::kResultAccepted);
  feed(mavlink::Attitude{});
  sys_status(false);
  tick(0.4);
  tick(0.5);
  EXPECT_TRUE(commands(mavlink::command::kSetMessageInterval).empty()) << "a stream at 0 Hz was asked";
}

TEST_F(SessionTest, ItWaitsForThePrearmChecksBeforeAskingForTheMode) {
  start(options(px4_profile()));
  found(kPx4Posctl, false);
  for (double s = 0.1; s < 0.6; s += 0.1) ASSERT_EQ(tick(s), Phase::WaitingForReady);
  EXPECT_TRUE(commands().empty()) << "commanded a vehicle that is not ready";
  sys_status(true);
  EXPECT_EQ(tick(0.7), Phase::Streaming);
}

TEST_F(SessionTest, ArduPilotAlsoWaitsForTheEkfsAbsolutePosition) {
  start(options(ardupilot_profile()));
  found(kArduStabilize, true);
  EXPECT_EQ(tick(0.1), Phase::WaitingForReady);
  ekf(0x0F | mavlink::ekf::kPosHorizAbs | mavlink::ekf::kConstPosMode);
  EXPECT_EQ(tick(0.2), Phase::WaitingForReady);
  EXPECT_TRUE(commands().empty());
  ekf(0x0F | mavlink::ekf::kPosHorizAbs);
  EXPECT_EQ(tick(0.3), Phase::SwitchingMode);
}

TEST_F(SessionTest, NotReadyWithinReadyTimeoutFailsNamingWhatIsMissing) {
  auto o = options(px4_profile());
  o.ready_timeout_s = 0.5;
  start(o);
  found(kPx4Posctl, false);
  EXPECT_EQ(tick(0.5), Phase::WaitingForReady);
  EXPECT_EQ(tick(0.6), Phase::Failed);
  EXPECT_NE(session_->failure().find("vehicle.ready_timeout_s = 0.5 s"), std::string::npos) << session_->failure();
  EXPECT_NE(session_->failure().find("pre-arm checks to pass"), std::string::npos) << session_->failure();
}

TEST_F(SessionTest, TheModeCountsAsEnteredOnlyWhenTheHeartbeatShowsIt) {
  start(options(ardupilot_profile()));
  found(kArduStabilize, true);
  ekf(mavlink::ekf::kPosHorizAbs);
  EXPECT_EQ(tick(0.1), Phase::SwitchingMode);
  tick(0.2);
  auto asked = commands(mavlink::command::kDoSetMode);
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].param[0], 1.0f);  // MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
  EXPECT_EQ(asked[0].param[1], 4.0f);  // GUIDED
  ack(mavlink::command::kDoSetMode, mavlink::kResultAccepted);
  for (double s = 0.3; s < 3; s += 0.1) ASSERT_EQ(tick(s), Phase::SwitchingMode) << "at " << s;
  EXPECT_TRUE(commands(mavlink::command::kDoSetMode).empty()) << "an accepted mode change was sent again";
  EXPECT_TRUE(commands(mavlink::command::kComponentArmDisarm).empty());
  heartbeat(kArduGuided);
  EXPECT_EQ(tick(3.1), Phase::Arming);
}

TEST_F(SessionTest, Px4AsksForOffboardAfterStreamingSetpoints) {
  start(options(px4_profile()));  // stream_before_mode_s 1
  found(kPx4Posctl, true);
  EXPECT_EQ(tick(0.1), Phase::Streaming);
  int setpoints = 0;
  for (double s = 0.2; s < 1.05; s += 0.1) {
    ASSERT_EQ(tick(s), Phase::Streaming);
    for (const auto& f : sent()) setpoints += mavlink::as<mavlink::SetPositionTargetLocalNed>(f).has_value();
  }
  EXPECT_GE(setpoints, 8);
  EXPECT_EQ(tick(1.1), Phase::SwitchingMode);
  tick(1.2);
  const auto asked = commands(mavlink::command::kDoSetMode);
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].param[1], 6.0f);  // OFFBOARD
  heartbeat(kPx4Offboard);
  EXPECT_EQ(tick(1.3), Phase::Arming);
}

TEST_F(SessionTest, ARefusedModeIsAskedAgainUntilModeTimeout) {
  auto o = options(ardupilot_profile());
  o.mode_timeout_s = 3;
  start(o);
  found(kArduStabilize, true);
  ekf(mavlink::ekf::kPosHorizAbs);
  EXPECT_EQ(tick(0.1), Phase::SwitchingMode);
  int asked = 0;
  double s = 0.1;
  while (session_->phase() == Phase::SwitchingMode && s < 10) {
    tick(s += 0.1);
    for (const auto& c : commands(mavlink::command::kDoSetMode)) {
      EXPECT_EQ(c.confirmation, asked);
      ++asked;
      ack(mavlink::command::kDoSetMode, mavlink::kResultTemporarilyRejected);
    }
  }
  EXPECT_EQ(session_->phase(), Phase::Failed);
  EXPECT_NEAR(s, 3.2, 0.01);
  EXPECT_EQ(asked, 3);  // at 0.2, 1.2 and 2.2 s
  EXPECT_NE(session_->failure().find("vehicle.mode_timeout_s = 3 s"), std::string::npos) << session_->failure();
  EXPECT_NE(session_->failure().find("GUIDED"), std::string::npos) << session_->failure();
}

TEST_F(SessionTest, ARefusedArmIsAskedAgainEveryCommandTimeoutUntilArmTimeout) {
  auto o = options(ardupilot_profile());
  o.command_timeout_s = 1.0;
  o.arm_timeout_s = 5;
  start(o);
  found(kArduStabilize, true);
  ekf(mavlink::ekf::kPosHorizAbs);
  tick(0.1);
  heartbeat(kArduGuided);
  ASSERT_EQ(tick(0.2), Phase::Arming);
  status_text(2, "Arm: Throttle too high");
  std::vector<double> asked_at;
  double s = 0.2;
  while (session_->phase() == Phase::Arming && s < 20) {
    tick(s += 0.1);
    for (const auto& c : commands(mavlink::command::kComponentArmDisarm)) {
      EXPECT_EQ(c.param[0], 1.0f);  // arm
      EXPECT_EQ(c.target_system, 1);
      asked_at.push_back(s);
      ack(mavlink::command::kComponentArmDisarm, mavlink::kResultDenied);
    }
  }
  EXPECT_EQ(session_->phase(), Phase::Failed);
  EXPECT_NEAR(s, 5.3, 0.01) << "not failed just after arm_timeout_s";
  ASSERT_EQ(asked_at.size(), 5u);  // at 0.3, 1.3, .. 4.3 s
  for (std::size_t i = 1; i < asked_at.size(); ++i) EXPECT_NEAR(asked_at[i] - asked_at[i - 1], 1.0, 0.01);
  EXPECT_NE(session_->failure().find("vehicle.arm_timeout_s = 5 s"), std::string::npos) << session_->failure();
  EXPECT_NE(session_->failure().find("Arm: Throttle too high"), std::string::npos)
      << "the autopilot's last message is not in the reason: " << session_->failure();
  EXPECT_TRUE(commands(mavlink::command::kNavLand).empty()) << "landing a vehicle that never armed";
}

TEST_F(SessionTest, AnUnansweredArmIsSentAgainWithAGrowingConfirmation) {
  start(options(ardupilot_profile()));
  found(kArduStabilize, true);
  ekf(mavlink::ekf::kPosHorizAbs);
  tick(0.1);
  heartbeat(kArduGuided);
  tick(0.2);
  std::vector<int> confirmations;
  for (double s = 0.3; s < 3.35; s += 0.1) {
    tick(s);
    for (const auto& c : commands(mavlink::command::kComponentArmDisarm)) confirmations.push_back(c.confirmation);
  }
  EXPECT_EQ(confirmations, (std::vector<int>{0, 1, 2, 3}));
  heartbeat(kArduGuided, true);
  EXPECT_EQ(tick(3.4), Phase::TakingOff);
}

TEST_F(SessionTest, ArduPilotTakesOffByCommand) {
  start(options(ardupilot_profile()));
  arm_ardupilot();
  commands();
  tick(0.4);
  const auto takeoff = commands(mavlink::command::kNavTakeoff);
  ASSERT_EQ(takeoff.size(), 1u);
  EXPECT_FLOAT_EQ(takeoff[0].param[6], 1.5f);
  position(1.45);
  EXPECT_EQ(tick(0.5), Phase::Flying);
  EXPECT_TRUE(session_->controller_may_run());
}

TEST_F(SessionTest, StatusTextIsLogged) {
  start(options(ardupilot_profile()));
  heartbeat(kArduStabilize);
  status_text(4, "PreArm: Need Position Estimate");
  status_text(6, "EKF3 IMU0 is using GPS");
  EXPECT_NE(log_text_.str().find("warning autopilot says: PreArm: Need Position Estimate\n"), std::string::npos)
      << log_text_.str();
  EXPECT_NE(log_text_.str().find("info autopilot says: EKF3 IMU0 is using GPS\n"), std::string::npos) << log_text_.str();
  const std::string fifty(50, 'x');
  status_text(6, fifty);  // no terminating zero
  EXPECT_NE(log_text_.str().find("autopilot says: " + fifty + "\n"), std::string::npos) << log_text_.str();
}

TEST_F(SessionTest, StatusTextFromAnotherSystemIsNotLogged) {
  start(options(ardupilot_profile()));
  heartbeat(kArduStabilize);
  mavlink::Encoder stranger(7, 1);
  mavlink::StatusText m;
  m.severity = 2;
  std::memcpy(m.text.data(), "not ours", 8);
  wire_->to_session.push_back(stranger.encode(m));
  session_->receive(0ms);
  EXPECT_EQ(log_text_.str().find("not ours"), std::string::npos) << log_text_.str();
}

TEST_F(SessionTest, StopBeforeArmingStopsWithoutCommanding) {
  start(options(px4_profile()));
  found(kPx4Posctl, false);
  EXPECT_EQ(tick(0.1), Phase::WaitingForReady);
  session_->request_stop(at(0.2));
  EXPECT_EQ(session_->phase(), Phase::Stopped);
  EXPECT_TRUE(session_->finished());
  EXPECT_TRUE(session_->failure().empty());
  EXPECT_EQ(tick(0.3), Phase::Stopped);
  EXPECT_TRUE(commands().empty()) << "no NAV_LAND or anything else for a vehicle on the ground";
}

TEST_F(SessionTest, StopWhileFlyingLandsAndEndsLandedWhenDisarmed) {
  start(options(px4_profile()));
  double s = fly_px4();
  const auto c = forward(0.5);
  tick(s += 0.1, &c);
  session_->request_stop(at(s += 0.1));
  EXPECT_EQ(session_->phase(), Phase::Landing);
  EXPECT_FALSE(session_->controller_may_run());
  const auto land = commands(mavlink::command::kNavLand);
  ASSERT_EQ(land.size(), 1u);
  EXPECT_EQ(land[0].target_system, 1);
  EXPECT_EQ(land[0].target_component, 1);
  heartbeat(kPx4Land, true);
  EXPECT_EQ(tick(s += 0.1), Phase::Landing) << "landed while still armed";
  EXPECT_FALSE(session_->finished());
  heartbeat(kPx4Land, false);
  EXPECT_EQ(tick(s += 0.1), Phase::Landed);
  EXPECT_TRUE(session_->finished());
  EXPECT_TRUE(session_->failure().empty()) << session_->failure();
  EXPECT_TRUE(session_->was_airborne());
}

TEST_F(SessionTest, StopWhileFlyingWithOnStopHoverLeavesTheVehicleHovering) {
  auto o = options(px4_profile());
  o.on_stop = OnStop::Hover;
  start(o);
  double s = fly_px4();
  session_->request_stop(at(s += 0.1));
  EXPECT_EQ(session_->phase(), Phase::Stopped);
  EXPECT_TRUE(session_->finished());
  bool hover = false;
  for (const auto& f : sent()) {
    if (const auto sp = mavlink::as<mavlink::SetPositionTargetLocalNed>(f)) hover = sp->vx == 0 && sp->vy == 0;
    if (const auto cmd = mavlink::as<mavlink::CommandLong>(f)) {
      EXPECT_NE(cmd->command, mavlink::command::kNavLand);
    }
  }
  EXPECT_TRUE(hover) << "no last hover setpoint";
}

TEST_F(SessionTest, AnUnansweredLandIsSentAgain) {
  start(options(ardupilot_profile()));
  double s = fly_ardupilot();
  session_->request_stop(at(s));
  EXPECT_EQ(commands(mavlink::command::kNavLand).size(), 1u);
  for (int i = 0; i < 10; ++i) tick(s += 0.1);
  EXPECT_EQ(commands(mavlink::command::kNavLand).size(), 1u) << "one resend after command_timeout_s";
  ack(mavlink::command::kNavLand, mavlink::kResultAccepted);
  for (int i = 0; i < 30; ++i) tick(s += 0.1);
  EXPECT_TRUE(commands(mavlink::command::kNavLand).empty()) << "an accepted NAV_LAND was sent again";
  heartbeat(kArduLand, false);
  EXPECT_EQ(tick(s += 0.1), Phase::Landed);
}

TEST_F(SessionTest, StillArmedAfterLandTimeoutFails) {
  auto o = options(ardupilot_profile());
  o.land_timeout_s = 5;
  start(o);
  double s = fly_ardupilot();
  session_->request_stop(at(s));
  const double asked = s;
  while (session_->phase() == Phase::Landing && s < asked + 10) tick(s += 0.1);
  EXPECT_EQ(session_->phase(), Phase::Failed);
  EXPECT_NEAR(s - asked, 5.1, 0.01);
  EXPECT_NE(session_->failure().find("vehicle.land_timeout_s"), std::string::npos) << session_->failure();
}

TEST_F(SessionTest, GivingUpAfterArmingLandsFirstThenFails) {
  start(options(px4_profile()));
  double s = fly_px4();
  session_->abort("controller failed at step 12: boom", at(s += 0.1));
  EXPECT_EQ(session_->phase(), Phase::Landing);
  EXPECT_FALSE(session_->finished());
  EXPECT_EQ(session_->failure(), "controller failed at step 12: boom");
  EXPECT_EQ(commands(mavlink::command::kNavLand).size(), 1u);
  EXPECT_EQ(tick(s += 0.1), Phase::Landing);
  heartbeat(kPx4Land, false);
  EXPECT_EQ(tick(s += 0.1), Phase::Failed);
  EXPECT_TRUE(session_->finished());
  EXPECT_EQ(session_->failure(), "controller failed at step 12: boom");
}

TEST_F(SessionTest, GivingUpBeforeArmingFailsAtOnce) {
  start(options(px4_profile()));
  heartbeat(kPx4Posctl);
  begin_time_line();
  tick(0);
  session_->abort("controller failed at step 0: boom", at(0.1));
  EXPECT_EQ(session_->phase(), Phase::Failed);
  EXPECT_EQ(session_->failure(), "controller failed at step 0: boom");
  EXPECT_TRUE(commands(mavlink::command::kNavLand).empty());
}

TEST_F(SessionTest, ATakeoffThatDoesNotReachItsAltitudeLandsThenFails) {
  auto o = options(px4_profile());
  o.takeoff_timeout_s = 2;
  start(o);
  found(kPx4Posctl, true);
  double s = 0;
  while (session_->phase() != Phase::SwitchingMode && s < 3) tick(s += 0.1);
  heartbeat(kPx4Offboard);
  tick(s += 0.1);
  heartbeat(kPx4Offboard, true);
  ASSERT_EQ(tick(s += 0.1), Phase::TakingOff);
  position(0.4);
  const double since = s;
  while (session_->phase() == Phase::TakingOff && s < since + 5) tick(s += 0.1);
  EXPECT_EQ(session_->phase(), Phase::Landing);
  EXPECT_NEAR(s - since, 2.1, 0.01);
  EXPECT_NE(session_->failure().find("vehicle.takeoff_timeout_s = 2 s"), std::string::npos) << session_->failure();
  EXPECT_EQ(commands(mavlink::command::kNavLand).size(), 1u);
  heartbeat(kPx4Land, false);
  EXPECT_EQ(tick(s += 0.1), Phase::Failed);
}

TEST_F(SessionTest, LeavingTheControlModeWhileFlyingIsAPilotTakeover) {
  start(options(px4_profile()));
  double s = fly_px4();
  heartbeat(kPx4Posctl, true);
  EXPECT_EQ(tick(s += 0.1), Phase::PilotTookOver);
  EXPECT_TRUE(session_->faulted());
  sent();
  tick(s += 0.1);
  for (const auto& f : sent()) {
    EXPECT_FALSE(mavlink::as<mavlink::SetPositionTargetLocalNed>(f)) << "a setpoint after the takeover";
    EXPECT_FALSE(mavlink::as<mavlink::CommandLong>(f)) << "a command after the takeover";
  }
}

TEST_F(SessionTest, FlyingSetpointsAreRamped) {
  start(options(px4_profile()));
  double s = fly_px4();
  const auto c = forward(1.0);
  std::vector<float> vx;
  for (int i = 0; i < 12; ++i) {
    tick(s += 0.1, &c);
    for (const auto& f : sent()) {
      if (const auto sp = mavlink::as<mavlink::SetPositionTargetLocalNed>(f)) vx.push_back(sp->vx);
    }
  }
  ASSERT_EQ(vx.size(), 12u);
  EXPECT_NEAR(vx[0], 0.1f, 1e-5);
  EXPECT_NEAR(vx[9], 1.0f, 1e-5);
  EXPECT_NEAR(vx[11], 1.0f, 1e-5);
}

// ArduPilot takes off by command and sends no setpoint before Flying: its first flying setpoint
// is still one tick of ramp, not a jump by the 0.5 s that dt is clamped to. (At d80d176 it jumped
// to 0.5 m/s, dt being the time since the epoch; 4049a4e starts the ramp when Flying begins.)
TEST_F(SessionTest, ArduPilotsFirstFlyingSetpointIsOneTickOfRamp) {
  start(options(ardupilot_profile()));
  double s = fly_ardupilot();
  const auto c = forward(1.0);
  tick(s += 0.1, &c);
  float vx = -1;
  for (const auto& f : sent()) {
    if (const auto sp = mavlink::as<mavlink::SetPositionTargetLocalNed>(f)) vx = sp->vx;
  }
  ASSERT_GE(vx, 0.0f) << "no setpoint";
  EXPECT_NEAR(vx, 0.1f, 1e-5f);
}

}  // namespace
}  // namespace swarmsweep::autopilot
