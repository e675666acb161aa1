// A landing's ways down (LandingStage): NAV_LAND, then the autopilot's land mode, then a descent of
// the agent's own, each tried when the one before was refused or did not show in time, and
// setpoints streamed at every step until the autopilot shows its land mode.
#include "session_fixture.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::autopilot {
namespace {

using namespace session_testing;

class LandingTest : public SessionTest {
 protected:
  struct Sent {
    std::vector<mavlink::SetPositionTargetLocalNed> setpoints;
    std::vector<mavlink::CommandLong> commands;  // all but SET_MESSAGE_INTERVAL
  };
  Sent split() {
    Sent out;
    for (const auto& f : sent()) {
      if (const auto sp = mavlink::as<mavlink::SetPositionTargetLocalNed>(f)) out.setpoints.push_back(*sp);
      if (const auto c = mavlink::as<mavlink::CommandLong>(f); c && c->command != mavlink::command::kSetMessageInterval) {
        out.commands.push_back(*c);
      }
    }
    return out;
  }
  static int count(const std::vector<mavlink::CommandLong>& commands, std::uint16_t id) {
    return static_cast<int>(std::count_if(commands.begin(), commands.end(), [&](const auto& c) { return c.command == id; }));
  }
  // Ticks every 0.1 s for `seconds`; every tick must send one setpoint. Returns what was sent.
  Sent tick_streaming(double& s, double seconds) {
    Sent all;
    for (int i = 0; i < std::lround(seconds * 10); ++i) {
      tick(s += 0.1);
      const Sent one = split();
      EXPECT_EQ(one.setpoints.size(), 1u) << "no setpoint at " << s << " s while " << to_string(session_->landing_stage());
      all.setpoints.insert(all.setpoints.end(), one.setpoints.begin(), one.setpoints.end());
      all.commands.insert(all.commands.end(), one.commands.begin(), one.commands.end());
    }
    return all;
  }
  static mavlink::CommandLong first(const std::vector<mavlink::CommandLong>& commands, std::uint16_t id) {
    const auto it = std::find_if(commands.begin(), commands.end(), [&](const auto& c) { return c.command == id; });
    return it == commands.end() ? mavlink::CommandLong{} : *it;
  }
  // Stops the flight at `s`; the autopilot answers NAV_LAND, then the land mode, with these results:
  // the session is then descending on its own.
  void refuse_both(double& s, std::uint8_t land_result, std::uint8_t mode_result) {
    session_->request_stop(at(s));
    split();
    ack(mavlink::command::kNavLand, land_result);
    tick_streaming(s, 0.1);
    ack(mavlink::command::kDoSetMode, mode_result);
    tick_streaming(s, 0.1);
    ASSERT_EQ(session_->landing_stage(), LandingStage::Descent);
  }
  bool logged(const std::string& text) const { return log_text_.str().find(text) != std::string::npos; }
};

TEST_F(LandingTest, ARefusedLandCommandAsksForTheLandModeAtOnceAndKeepsStreaming) {
  start(options(px4_profile()));
  double s = fly_px4();
  const auto c = forward(1.0);
  for (int i = 0; i < 40; ++i) tick(s += 0.1, &c);  // long enough for the local z to reach 1.5 m
  session_->request_stop(at(s));
  EXPECT_EQ(session_->landing_stage(), LandingStage::Command);
  EXPECT_EQ(count(split().commands, mavlink::command::kNavLand), 1);
  ack(mavlink::command::kNavLand, mavlink::kResultUnsupported);
  const Sent first = tick_streaming(s, 0.1);
  EXPECT_EQ(session_->landing_stage(), LandingStage::Mode) << "a land command refused for good is not asked again";
  ASSERT_EQ(count(first.commands, mavlink::command::kDoSetMode), 1);
  const auto mode = LandingTest::first(first.commands, mavlink::command::kDoSetMode);
  EXPECT_EQ(mode.param[0], 1);
  EXPECT_EQ(mode.param[1], 4) << "PX4 main mode AUTO";
  EXPECT_EQ(mode.param[2], 6) << "PX4 sub mode LAND";
  EXPECT_TRUE(logged("NAV_LAND refused (unsupported, result 3): asking for the autopilot's AUTO.LAND mode")) << log_text_.str();
  EXPECT_FALSE(logged("refused NAV_LAND")) << "a second line, saying it is asked again: " << log_text_.str();
  // The setpoints hold the altitude (PX4: local z) and slow down at the ramp, not at once.
  const Sent holding = tick_streaming(s, 0.5);
  EXPECT_EQ(holding.setpoints.front().coordinate_frame, mavlink::frame::kLocalNed);
  EXPECT_GT(std::hypot(holding.setpoints.front().vx, holding.setpoints.front().vy), 0.2);
  EXPECT_NEAR(holding.setpoints.back().z, -1.5, 0.05);
  ack(mavlink::command::kDoSetMode, mavlink::kResultAccepted);
  heartbeat(kPx4Land, true);
  tick(s += 0.1);
  EXPECT_EQ(session_->landing_stage(), LandingStage::ByAutopilot);
  EXPECT_TRUE(logged("the autopilot is landing (its heartbeat shows AUTO.LAND)")) << log_text_.str();
  split();
  for (int i = 0; i < 5; ++i) tick(s += 0.1);
  const Sent after = split();
  EXPECT_TRUE(after.setpoints.empty()) << "setpoints after the autopilot took over";
  EXPECT_TRUE(after.commands.empty());
  heartbeat(kPx4Land, false);
  EXPECT_EQ(tick(s += 0.1), Phase::Landed);
  EXPECT_TRUE(session_->failure().empty()) << session_->failure();
}

TEST_F(LandingTest, AnUnansweredLandCommandIsAskedUntilLandCommandTimeoutThenTheLandMode) {
  auto o = options(ardupilot_profile());
  o.land_command_timeout_s = 3;
  start(o);
  double s = fly_ardupilot();
  session_->request_stop(at(s));
  split();
  const Sent waiting = tick_streaming(s, 2.9);
  EXPECT_EQ(session_->landing_stage(), LandingStage::Command) << "gave up on NAV_LAND before its time-out";
  EXPECT_EQ(count(waiting.commands, mavlink::command::kNavLand), 2) << "resent every command_timeout_s (1 s)";
  EXPECT_EQ(count(waiting.commands, mavlink::command::kDoSetMode), 0);
  const Sent next = tick_streaming(s, 0.3);
  EXPECT_EQ(session_->landing_stage(), LandingStage::Mode);
  ASSERT_EQ(count(next.commands, mavlink::command::kDoSetMode), 1);
  EXPECT_EQ(first(next.commands, mavlink::command::kDoSetMode).param[1], 9) << "ArduCopter LAND";
  EXPECT_TRUE(logged("NAV_LAND did not land it within vehicle.land_command_timeout_s = 3 s (unanswered): asking for the "
                     "autopilot's LAND mode"))
      << log_text_.str();
  heartbeat(kArduLand, true);
  tick(s += 0.1);
  EXPECT_EQ(session_->landing_stage(), LandingStage::ByAutopilot);
}

TEST_F(LandingTest, AnAcceptedLandCommandThatNeverShowsFallsBackAfterItsTimeout) {
  start(options(ardupilot_profile()));  // land_command_timeout_s 5
  double s = fly_ardupilot();
  session_->request_stop(at(s));
  split();
  ack(mavlink::command::kNavLand, mavlink::kResultAccepted);
  tick_streaming(s, 4.9);
  EXPECT_EQ(session_->landing_stage(), LandingStage::Command);
  tick_streaming(s, 0.2);
  EXPECT_EQ(session_->landing_stage(), LandingStage::Mode);
  EXPECT_TRUE(logged("(accepted, result 0)")) << log_text_.str();
}

TEST_F(LandingTest, ARefusedLandModeDescendsOnTheAgentsOwnSetpoints) {
  start(options(px4_profile()));
  double s = fly_px4();
  const auto c = forward(1.0);
  for (int i = 0; i < 10; ++i) tick(s += 0.1, &c);
  refuse_both(s, mavlink::kResultUnsupported, mavlink::kResultDenied);
  const Sent descent = tick_streaming(s, 2.0);
  EXPECT_TRUE(logged("AUTO.LAND mode refused (denied, result 2): descending on our own setpoints at 0.50 m/s in OFFBOARD"))
      << log_text_.str();
  for (const auto& sp : descent.setpoints) {
    EXPECT_EQ(sp.coordinate_frame, mavlink::frame::kBodyNed);
    EXPECT_EQ(sp.type_mask, mavlink::kMaskVelocityAndYawRate);
    EXPECT_FLOAT_EQ(sp.vz, 0.5f) << "down at max_climb_m_s";
    EXPECT_EQ(sp.yaw_rate, 0);
  }
  EXPECT_LT(std::abs(descent.setpoints.back().vx), 1e-6) << "still moving forward";
  EXPECT_EQ(count(descent.commands, mavlink::command::kDoSetMode), 0) << "in OFFBOARD: nothing to ask";
  EXPECT_EQ(count(descent.commands, mavlink::command::kNavLand), 0);
  heartbeat(kPx4Offboard, false);
  EXPECT_EQ(tick(s += 0.1), Phase::Landed);
  EXPECT_TRUE(logged("landed and disarmed")) << log_text_.str();
}

TEST_F(LandingTest, AnUnsupportedDoSetModeAsksForTheLandModeWithSetModeUntilLandModeTimeout) {
  start(options(px4_profile()));
  double s = fly_px4();
  session_->request_stop(at(s));
  const double asked = s;
  split();
  ack(mavlink::command::kNavLand, mavlink::kResultUnsupported);
  tick_streaming(s, 0.1);
  ack(mavlink::command::kDoSetMode, mavlink::kResultUnsupported);
  std::vector<mavlink::SetMode> set_modes;
  for (int i = 0; i < 30; ++i) {
    tick(s += 0.1);
    for (const auto& f : sent()) {
      if (const auto m = mavlink::as<mavlink::SetMode>(f)) set_modes.push_back(*m);
    }
  }
  EXPECT_EQ(session_->landing_stage(), LandingStage::Mode) << "an unsupported DO_SET_MODE is not the end of the land mode";
  EXPECT_TRUE(logged("landing (land mode): DO_SET_MODE unsupported: asking for the AUTO.LAND mode with SET_MODE"))
      << log_text_.str();
  ASSERT_EQ(set_modes.size(), 3u) << "every command_timeout_s";
  EXPECT_EQ(set_modes[0].custom_mode, kPx4Land);
  EXPECT_EQ(set_modes[0].base_mode & 1, 1) << "MAV_MODE_FLAG_CUSTOM_MODE_ENABLED";
  EXPECT_EQ(set_modes[0].target_system, 1);
  while (session_->landing_stage() == LandingStage::Mode && s < asked + 10) tick(s += 0.1);
  EXPECT_EQ(session_->landing_stage(), LandingStage::Descent);
  EXPECT_NEAR(s - asked, 5.2, 0.01) << "land_mode_timeout_s (5 s) from the stage's start at 0.1 s";
  EXPECT_TRUE(logged("(unsupported, result 3, then SET_MODE): descending")) << log_text_.str();
}

TEST_F(LandingTest, ALandModeShownAfterSetModeEndsTheSetpoints) {
  start(options(ardupilot_profile()));
  double s = fly_ardupilot();
  session_->request_stop(at(s));
  ack(mavlink::command::kNavLand, mavlink::kResultUnsupported);
  tick(s += 0.1);
  ack(mavlink::command::kDoSetMode, mavlink::kResultUnsupported);
  tick(s += 0.1);
  heartbeat(kArduLand, true);
  tick(s += 0.1);
  EXPECT_EQ(session_->landing_stage(), LandingStage::ByAutopilot);
}

TEST_F(LandingTest, TheOwnDescentOutsideTheControlModeAsksForItAgain) {
  start(options(px4_profile()));
  double s = fly_px4();
  refuse_both(s, mavlink::kResultUnsupported, mavlink::kResultDenied);
  heartbeat(kPx4Posctl, true);  // e.g. an offboard-loss failsafe before the landing began
  const Sent again = tick_streaming(s, 0.3);
  ASSERT_EQ(count(again.commands, mavlink::command::kDoSetMode), 1);
  EXPECT_EQ(first(again.commands, mavlink::command::kDoSetMode).param[1], 6) << "OFFBOARD";
}

TEST_F(LandingTest, AnOwnDescentStillArmedAfterLandDescentTimeoutFails) {
  auto o = options(ardupilot_profile());
  o.land_descent_timeout_s = 2;
  start(o);
  double s = fly_ardupilot();
  refuse_both(s, mavlink::kResultDenied, mavlink::kResultDenied);  // the descent began at s - 0.1
  tick_streaming(s, 1.9);
  EXPECT_EQ(session_->phase(), Phase::Landing);
  tick(s += 0.1);
  tick(s += 0.1);
  EXPECT_EQ(session_->phase(), Phase::Failed);
  EXPECT_NE(session_->failure().find("vehicle.land_descent_timeout_s"), std::string::npos) << session_->failure();
}

TEST_F(LandingTest, ALandingOnTheGroundHoldsStillInsteadOfClimbingToTheMinimumAltitude) {
  start(options(ardupilot_profile()));
  arm_ardupilot();
  session_->request_stop(at(0.4));
  ASSERT_EQ(session_->phase(), Phase::Landing);
  split();
  double s = 0.4;
  for (const auto& sp : tick_streaming(s, 0.5).setpoints) EXPECT_EQ(sp.vz, 0) << "climbs while landing on the ground";
}

}  // namespace
}  // namespace swarmsweep::autopilot
