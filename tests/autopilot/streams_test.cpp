// Telemetry asked of the autopilot with SET_MESSAGE_INTERVAL (StreamRequests), on explicit time points.
#include "swarmsweep/autopilot/streams.hpp"

#include <gtest/gtest.h>
#include <spdlog/logger.h>
#include <spdlog/sinks/ostream_sink.h>

#include <cmath>
#include <sstream>

namespace swarmsweep::autopilot {
namespace {

using namespace std::chrono_literals;

constexpr std::uint32_t kAttitude = mavlink::Attitude::kId;       // 30
constexpr std::uint32_t kSysStatus = mavlink::SysStatus::kId;     // 1
constexpr std::uint32_t kDistance = mavlink::DistanceSensor::kId;  // 132

// `s` seconds into the test, rounded to the millisecond (so that 0.1 s ticks add up exactly).
SteadyClock::time_point at(double s) {
  return SteadyClock::time_point{} + 1000s + std::chrono::milliseconds(std::llround(s * 1000));
}

struct Fixture {
  explicit Fixture(std::vector<StreamRate> wanted, double answer_timeout_s = 1.0)
      : sink(std::make_shared<spdlog::sinks::ostream_sink_mt>(log_text)),
        streams(std::move(wanted), answer_timeout_s, std::make_shared<spdlog::logger>("streams", sink)) {}
  // The message id asked for now, or -1 if nothing is due.
  long due(double s) {
    const auto c = streams.due(telemetry, at(s));
    if (!c) return -1;
    EXPECT_EQ(c->command, mavlink::command::kSetMessageInterval);
    return static_cast<long>(c->param[0]);
  }
  std::ostringstream log_text;
  std::shared_ptr<spdlog::sinks::ostream_sink_mt> sink;
  StreamRequests streams;
  Telemetry telemetry;
};

TEST(StreamRequests, ParamsAreTheMessageIdAndTheIntervalInMicroseconds) {
  Fixture f({{kAttitude, "ATTITUDE", 50}, {kSysStatus, "SYS_STATUS", 3}, {kDistance, "DISTANCE_SENSOR", 6}});
  const auto expect_request = [&](double s, std::uint32_t id, float interval_us) {
    const auto c = f.streams.due(f.telemetry, at(s));
    ASSERT_TRUE(c);
    EXPECT_EQ(c->command, mavlink::command::kSetMessageInterval);
    EXPECT_EQ(c->param[0], static_cast<float>(id));
    EXPECT_EQ(c->param[1], interval_us);
    for (int i = 2; i < 7; ++i) EXPECT_EQ(c->param[i], 0.0f) << "param" << i + 1;
    f.streams.take_ack(mavlink::kResultAccepted, at(s));
  };
  expect_request(0, kAttitude, 20000);
  expect_request(0.1, kSysStatus, 333333);  // round(1e6 / 3)
  expect_request(0.2, kDistance, 166667);   // round(166666.67), not truncated
}

TEST(StreamRequests, OneRequestIsOutstandingAtATimeAndAnAcceptedAckMovesOn) {
  Fixture f({{kAttitude, "ATTITUDE", 50}, {kSysStatus, "SYS_STATUS", 2}});
  EXPECT_EQ(f.due(0), kAttitude);
  EXPECT_EQ(f.due(0.1), -1) << "a second request while the first is unanswered";
  EXPECT_EQ(f.due(0.9), -1);
  f.streams.take_ack(mavlink::kResultAccepted, at(0.95));
  EXPECT_EQ(f.due(0.95), kSysStatus);
  EXPECT_EQ(f.due(1.0), -1);
  f.streams.take_ack(mavlink::kResultAccepted, at(1.05));
  EXPECT_EQ(f.due(1.1), -1) << "both accepted: nothing more to ask";
  EXPECT_TRUE(f.streams.all_answered());
}

TEST(StreamRequests, ARateOfZeroIsNeverAsked) {
  Fixture f({{kAttitude, "ATTITUDE", 0}, {kSysStatus, "SYS_STATUS", 2}, {kDistance, "DISTANCE_SENSOR", 0}});
  EXPECT_EQ(f.due(0), kSysStatus);
  f.streams.take_ack(mavlink::kResultAccepted, at(0.1));
  for (double s = 0.1; s < 5; s += 0.1) {
    f.telemetry.last_seen[kSysStatus] = at(s);  // arriving: not asked again either
    ASSERT_EQ(f.due(s), -1) << "at " << s;
  }
  EXPECT_TRUE(f.streams.all_answered());
  EXPECT_EQ(f.streams.summary().find("ATTITUDE"), std::string::npos) << f.streams.summary();
}

TEST(StreamRequests, NothingWantedIsAllAnsweredAtOnce) {
  Fixture f({{kAttitude, "ATTITUDE", 0}});
  EXPECT_EQ(f.due(0), -1);
  EXPECT_TRUE(f.streams.all_answered());
}

TEST(StreamRequests, ARefusedStreamIsNeverAskedAgain) {
  for (const std::uint8_t result : {mavlink::kResultDenied, mavlink::kResultUnsupported, mavlink::kResultFailed}) {
    Fixture f({{kDistance, "DISTANCE_SENSOR", 10}, {kAttitude, "ATTITUDE", 50}});
    EXPECT_EQ(f.due(0), kDistance);
    f.streams.take_ack(result, at(0.1));
    EXPECT_EQ(f.due(0.1), kAttitude) << "the refusal moves on to the next stream";
    f.streams.take_ack(mavlink::kResultAccepted, at(0.2));
    f.telemetry.last_seen[kAttitude] = at(0.2);
    for (double s = 0.2; s < 100; s += 0.5) {
      f.telemetry.last_seen[kAttitude] = at(s);  // the accepted one keeps arriving
      ASSERT_EQ(f.due(s), -1) << "result " << int(result) << ", at " << s;
    }
    EXPECT_TRUE(f.streams.all_answered());
    EXPECT_NE(f.streams.summary().find("DISTANCE_SENSOR refused (" + std::to_string(result) + ")"), std::string::npos)
        << f.streams.summary();
    EXPECT_NE(f.log_text.str().find("refused the stream DISTANCE_SENSOR"), std::string::npos) << f.log_text.str();
  }
}

TEST(StreamRequests, ATemporarilyRejectedStreamIsAskedAgainAfterOneSecond) {
  Fixture f({{kAttitude, "ATTITUDE", 50}});
  EXPECT_EQ(f.due(0), kAttitude);
  f.streams.take_ack(mavlink::kResultTemporarilyRejected, at(0.2));
  EXPECT_FALSE(f.streams.all_answered());
  EXPECT_EQ(f.due(0.3), -1);
  EXPECT_EQ(f.due(1.1), -1) << "asked again sooner than 1 s after the rejection";
  EXPECT_EQ(f.due(1.2), kAttitude);
}

TEST(StreamRequests, OthersAreAskedWhileATemporarilyRejectedOneWaits) {
  Fixture f({{kAttitude, "ATTITUDE", 50}, {kSysStatus, "SYS_STATUS", 2}});
  EXPECT_EQ(f.due(0), kAttitude);
  f.streams.take_ack(mavlink::kResultTemporarilyRejected, at(0.1));
  EXPECT_EQ(f.due(0.2), kSysStatus);
  f.streams.take_ack(mavlink::kResultAccepted, at(0.3));
  EXPECT_EQ(f.due(0.4), -1);
  EXPECT_EQ(f.due(1.1), kAttitude);
}

TEST(StreamRequests, AnUnansweredRequestIsAskedAgainAfterTheAnswerTimeout) {
  Fixture f({{kAttitude, "ATTITUDE", 50}, {kSysStatus, "SYS_STATUS", 2}}, 1.5);
  EXPECT_EQ(f.due(0), kAttitude);
  EXPECT_EQ(f.due(1.4), -1);
  EXPECT_EQ(f.due(1.5), kAttitude) << "the same stream again, not the next one";
  EXPECT_NE(f.log_text.str().find("did not answer the request for ATTITUDE"), std::string::npos) << f.log_text.str();
  EXPECT_EQ(f.due(2.9), -1);
  EXPECT_EQ(f.due(3.0), kAttitude);
  f.streams.take_ack(mavlink::kResultAccepted, at(3.1));
  EXPECT_EQ(f.due(3.1), kSysStatus);
}

TEST(StreamRequests, AnAckWithNothingOutstandingIsIgnored) {
  Fixture f({{kAttitude, "ATTITUDE", 50}});
  f.streams.take_ack(mavlink::kResultAccepted, at(0));
  EXPECT_FALSE(f.streams.all_answered());
  EXPECT_EQ(f.due(0.1), kAttitude);
}

// Stopped: five intervals and at least 2 s without the message.
TEST(StreamRequests, AnAcceptedStreamThatStopsIsAskedAgain) {
  Fixture f({{kAttitude, "ATTITUDE", 50}});
  EXPECT_EQ(f.due(0), kAttitude);
  f.streams.take_ack(mavlink::kResultAccepted, at(0.1));
  double last = 0;
  for (int i = 6; i < 150; ++i) {  // at 50 Hz until 2.98 s
    last = i * 0.02;
    f.telemetry.last_seen[kAttitude] = at(last);
    ASSERT_EQ(f.due(last), -1) << "asked again while arriving, at " << last;
  }
  EXPECT_EQ(f.due(last + 1.9), -1) << "5 intervals are 0.1 s, but the minimum is 2 s";
  EXPECT_EQ(f.due(last + 2.05), kAttitude);
  EXPECT_NE(f.log_text.str().find("stream ATTITUDE stopped"), std::string::npos) << f.log_text.str();
}

TEST(StreamRequests, ASlowStreamCountsAsStoppedAfterFiveIntervals) {
  Fixture f({{kSysStatus, "SYS_STATUS", 0.5}});  // every 2 s: stopped after 10 s
  EXPECT_EQ(f.due(0), kSysStatus);
  f.streams.take_ack(mavlink::kResultAccepted, at(0.1));
  f.telemetry.last_seen[kSysStatus] = at(1);
  EXPECT_EQ(f.due(1), -1);
  EXPECT_EQ(f.due(10.9), -1);
  EXPECT_EQ(f.due(11.1), kSysStatus);
}

TEST(StreamRequests, AMessageSeenOnlyBeforeTheAckDoesNotCount) {
  Fixture f({{kAttitude, "ATTITUDE", 50}});
  f.telemetry.last_seen[kAttitude] = at(0);  // the autopilot's default stream, before our request
  EXPECT_EQ(f.due(0), kAttitude);
  f.streams.take_ack(mavlink::kResultAccepted, at(1));
  EXPECT_EQ(f.due(2.9), -1);
  EXPECT_EQ(f.due(3.1), kAttitude) << "2 s after the ACK without the message";
}

// Accepted but never sent (a rangefinder the vehicle does not have): asked ever more rarely.
TEST(StreamRequests, AnAcceptedStreamThatNeverArrivesIsAskedWithAGrowingBackoffUpTo30s) {
  Fixture f({{kDistance, "DISTANCE_SENSOR", 10}});
  std::vector<double> asked;
  for (int tick = 0; tick <= 3000; ++tick) {  // 300 s in 0.1 s ticks
    const double s = tick * 0.1;
    if (f.due(s) == kDistance) {
      asked.push_back(s);
      f.streams.take_ack(mavlink::kResultAccepted, at(s));
    }
  }
  ASSERT_GE(asked.size(), 8u);
  std::vector<double> gaps;
  for (std::size_t i = 1; i < asked.size(); ++i) gaps.push_back(asked[i] - asked[i - 1]);
  EXPECT_NEAR(gaps.front(), 2.0, 0.11) << "the first re-ask is when it counts as stopped";
  for (std::size_t i = 1; i < gaps.size(); ++i) EXPECT_GE(gaps[i], gaps[i - 1] - 1e-6) << "gap " << i;
  for (const double g : gaps) EXPECT_LE(g, 30.0 + 0.11);
  EXPECT_GT(gaps[3], gaps[0] + 1) << "the backoff does not grow";
  EXPECT_NEAR(gaps.back(), 30.0, 0.11) << "not capped at 30 s";
  EXPECT_NEAR(gaps[gaps.size() - 2], 30.0, 0.11);
  EXPECT_NE(f.log_text.str().find("accepted DISTANCE_SENSOR but does not send it yet"), std::string::npos);
}

// Once the stream has arrived, the backoff of its wait is over: when it stops, it is asked again
// as soon as it counts as stopped, as for any other stream.
TEST(StreamRequests, AStreamThatArrivesLateAndThenStopsIsAskedAgainWhenItCountsAsStopped) {
  Fixture f({{kAttitude, "ATTITUDE", 50}});
  double s = 0;
  int asks = 0;
  for (; asks < 5; s += 0.1) {  // asked at 0, 2, 4, 8, 16: the next backoff ask would be at 32
    if (f.due(s) == kAttitude) {
      ++asks;
      f.streams.take_ack(mavlink::kResultAccepted, at(s));
    }
  }
  const double arrived = s + 1;  // then it arrives for a second, and stops
  for (double a = s; a < arrived; a += 0.1) {
    f.telemetry.last_seen[kAttitude] = at(a);
    ASSERT_EQ(f.due(a), -1);
  }
  f.telemetry.last_seen[kAttitude] = at(arrived);
  EXPECT_EQ(f.due(arrived + 1.9), -1);
  EXPECT_EQ(f.due(arrived + 2.1), kAttitude) << "a stopped stream waited for the backoff of before it arrived";
}

TEST(StreamRequests, AReaskedStreamThatArrivesAgainIsNotAskedAgain) {
  Fixture f({{kAttitude, "ATTITUDE", 50}});
  EXPECT_EQ(f.due(0), kAttitude);
  f.streams.take_ack(mavlink::kResultAccepted, at(0));
  f.telemetry.last_seen[kAttitude] = at(0.5);
  EXPECT_EQ(f.due(2.6), kAttitude);  // stopped
  f.streams.take_ack(mavlink::kResultAccepted, at(2.7));
  for (double s = 2.8; s < 20; s += 0.1) {
    f.telemetry.last_seen[kAttitude] = at(s);
    ASSERT_EQ(f.due(s), -1) << "at " << s;
  }
}

TEST(StreamRequests, SummaryNamesEachStreamsState) {
  Fixture f({{kAttitude, "ATTITUDE", 50}, {kDistance, "DISTANCE_SENSOR", 10}, {kSysStatus, "SYS_STATUS", 2}});
  EXPECT_EQ(f.streams.summary(), "ATTITUDE unanswered, DISTANCE_SENSOR unanswered, SYS_STATUS unanswered");
  f.due(0);
  f.streams.take_ack(mavlink::kResultAccepted, at(0));
  f.due(0.1);
  f.streams.take_ack(mavlink::kResultDenied, at(0.1));
  f.due(0.2);
  EXPECT_EQ(f.streams.summary(), "ATTITUDE 50 Hz, DISTANCE_SENSOR refused (2), SYS_STATUS unanswered");
  EXPECT_FALSE(f.streams.all_answered());
  f.streams.take_ack(mavlink::kResultAccepted, at(0.3));
  EXPECT_TRUE(f.streams.all_answered());
  EXPECT_EQ(f.streams.summary(), "ATTITUDE 50 Hz, DISTANCE_SENSOR refused (2), SYS_STATUS 2 Hz");
}

// The header: "Every stream asked for has been answered (accepted or refused) at least once".
TEST(StreamRequests, AllAnsweredStaysTrueWhileAStoppedStreamIsAskedAgain) {
  Fixture f({{kAttitude, "ATTITUDE", 50}});
  EXPECT_EQ(f.due(0), kAttitude);
  f.streams.take_ack(mavlink::kResultAccepted, at(0));
  ASSERT_TRUE(f.streams.all_answered());
  EXPECT_EQ(f.due(2.1), kAttitude);  // never arrived: asked again
  EXPECT_TRUE(f.streams.all_answered());
}

TEST(StreamRequests, SummaryKeepsAFractionalRate) {
  Fixture f({{kSysStatus, "SYS_STATUS", 0.5}});
  f.due(0);
  f.streams.take_ack(mavlink::kResultAccepted, at(0));
  EXPECT_EQ(f.streams.summary(), "SYS_STATUS 0.5 Hz");
}

}  // namespace
}  // namespace swarmsweep::autopilot
