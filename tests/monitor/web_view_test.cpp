// The web view's server side (issue 8): the page and its assets are served; the event stream
// delivers the newest state of each kind, never a backlog, and ends when the run ends; a replay
// shows the recorded states and ends on the recorded coverage; bad controls are refused.
#include "event_hub.hpp"
#include "replay.hpp"
#include "support/short_recording.hpp"
#include "view_json.hpp"
#include "web_server.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <httplib.h>
#include <spdlog/sinks/null_sink.h>

#include <thread>

namespace swarmsweep::monitor {
namespace {

using nlohmann::json;

std::shared_ptr<spdlog::logger> quiet() {
  return std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>());
}

TEST(EventHub, AClientThatFallsBehindGetsOnlyTheNewestOfEachKind) {
  EventHub hub;
  std::uint64_t seen = 0;
  hub.publish("setup", "{}");
  for (int k = 0; k < 1000; ++k) hub.publish("state", "{\"step\":" + std::to_string(k) + "}");
  const auto events = hub.wait_newer(seen, std::chrono::milliseconds(0));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, "setup");
  EXPECT_EQ(events[1].data, "{\"step\":999}");
  EXPECT_TRUE(hub.wait_newer(seen, std::chrono::milliseconds(10)).empty());
  hub.publish("state", "{\"step\":1000}");
  EXPECT_EQ(hub.wait_newer(seen, std::chrono::milliseconds(0)).size(), 1u);
}

// A state's UAV is [x, y, z, yaw, flags, range_m, parent, link_ms]: the link age is the 8th
// element, -1 for a simulated UAV, and the first seven are as before.
TEST(StateJson, EachUavEndsWithItsTelemetryAge) {
  StateView v;
  v.step = 12;
  v.uavs.push_back({1.23449, -2.5, 1.5, 0.123456, 3, 10.0, -1});
  v.uavs.push_back({4.0, 5.0, 1.2, -1.0, 1, 0.0, 0, 250});
  const auto s = json::parse(state_json(v));
  ASSERT_EQ(s["uavs"].size(), 2u);
  EXPECT_EQ(s["uavs"][0], json::parse("[1.234, -2.5, 1.5, 0.1235, 3, 10.0, -1, -1]"));
  EXPECT_EQ(s["uavs"][1], json::parse("[4.0, 5.0, 1.2, -1.0, 1, 0.0, 0, 250]"));
}

class Served : public ::testing::Test {
 protected:
  void SetUp() override {
    server = std::make_unique<WebServer>(hub, default_web_dir(), quiet());
    port = server->start("127.0.0.1", 0);
  }
  httplib::Client client() {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(10, 0);
    return c;
  }
  EventHub hub;
  std::unique_ptr<WebServer> server;
  int port = 0;
};

TEST_F(Served, ThePageAndItsAssetsAreServed) {
  auto c = client();
  for (const auto& [path, type, needle] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"/", "text/html", "<svg id=\"arena\""}, {"/app.js", "text/javascript", "EventSource"},
           {"/style.css", "text/css", "#arena"}}) {
    auto res = c.Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 200) << path;
    EXPECT_NE(res->get_header_value("Content-Type").find(type), std::string::npos) << path;
    EXPECT_NE(res->body.find(needle), std::string::npos) << path;
  }
  auto missing = c.Get("/nothing-here");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST_F(Served, TheEventStreamDeliversStatesAndEndsWithTheRun) {
  hub.publish("setup", "{\"mode\":\"live\"}");
  std::thread run([&] {
    for (int k = 1; k <= 20; ++k) {
      hub.publish("state", "{\"step\":" + std::to_string(k) + "}");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    hub.publish("end", "{\"completed\":true}");
    hub.close();
  });
  std::string stream;
  auto c = client();
  auto res = c.Get("/events", [&](const char* data, std::size_t n) {
    stream.append(data, n);
    return true;
  });
  run.join();
  ASSERT_TRUE(res) << "the stream did not end cleanly";
  EXPECT_EQ(res->status, 200);
  EXPECT_NE(stream.find("event: setup\ndata: {\"mode\":\"live\"}\n\n"), std::string::npos);
  EXPECT_NE(stream.find("event: state\n"), std::string::npos);
  EXPECT_NE(stream.find("event: end\ndata: {\"completed\":true}"), std::string::npos);
  EXPECT_NE(stream.find("\"step\":20"), std::string::npos) << "the last state before the end was not delivered";
}

TEST_F(Served, AClientJoiningAfterTheEndGetsTheFinalStateThenTheStreamEnds) {
  hub.publish("state", "{\"step\":7}");
  hub.publish("end", "{}");
  hub.close();
  auto c = client();
  auto res = c.Get("/events");
  ASSERT_TRUE(res);
  EXPECT_NE(res->body.find("{\"step\":7}"), std::string::npos);
  EXPECT_NE(res->body.find("event: end"), std::string::npos);
}

TEST(WebServer, StopsEvenRightAfterStarting) {
  EventHub hub;
  for (int i = 0; i < 20; ++i) {
    WebServer server(hub, default_web_dir(), quiet());
    server.start("127.0.0.1", 0);
    server.stop();
  }
  SUCCEED() << "every stop returned";
}

// Streams beyond the limit are refused at once, and the page and the controls still answer.
TEST_F(Served, TooManyStreamsAreRefusedAndThePageStillAnswers) {
  std::atomic<bool> release{false};
  std::atomic<int> open{0};
  std::vector<std::thread> viewers;
  for (int i = 0; i < 24; ++i) {
    viewers.emplace_back([&] {
      auto c = client();
      bool counted = false;
      c.Get("/events", [&](const char*, std::size_t) {
        if (!counted) ++open, counted = true;
        while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        return false;
      });
    });
  }
  hub.publish("state", "{}");
  for (int i = 0; i < 500 && open < 24; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(open, 24);
  auto c = client();
  auto extra = c.Get("/events");
  ASSERT_TRUE(extra);
  EXPECT_EQ(extra->status, 503);
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  release = true;
  for (auto& v : viewers) v.join();
}

TEST_F(Served, APortInUseIsAnError) {
  WebServer second(hub, default_web_dir(), quiet());
  try {
    second.start("127.0.0.1", port);
    FAIL() << "a second server bound port " << port;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("port in use"), std::string::npos) << e.what();
  }
}

// 192.0.2.1 is TEST-NET-1, for documentation only: no machine has it. (A host that is no address
// at all is not tried: its look-up would go to DNS.)
TEST_F(Served, AnAddressOfAnotherMachineSaysSo) {
  std::ifstream nonlocal("/proc/sys/net/ipv4/ip_nonlocal_bind");
  int allowed = 0;
  if (nonlocal >> allowed && allowed) GTEST_SKIP() << "net.ipv4.ip_nonlocal_bind is on: any address binds";
  WebServer other(hub, default_web_dir(), quiet());
  try {
    other.start("192.0.2.1", 0);
    FAIL() << "served on 192.0.2.1";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("192.0.2.1 is not an address of this machine"), std::string::npos) << e.what();
  }
}

TEST_F(Served, ALiveRunHasNoReplayControls) {
  auto res = client().Post("/api/control", "{\"play\":false}", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
}

// Replay: the states shown are the recorded ones, seeking works both ways, the end shows the
// recorded coverage, and a bad control is a 400 with a reason.
TEST_F(Served, AReplayShowsTheRecordedStatesAndEndsOnTheRecordedCoverage) {
  const auto recorded = testing_support::short_run(300);
  Replay replay(record::decode(recorded.bytes), json{{"covered_fraction", recorded.covered_fraction}}, hub, 10);
  server->on_control([&](const std::string& body) { return replay.control(body); });
  auto c = client();
  auto state_at = [&](std::int64_t step) {
    auto res = c.Post("/api/control", json{{"play", false}, {"seek", step}}.dump(), "application/json");
    EXPECT_TRUE(res && res->status == 200);
    return json::parse(hub.snapshot().at("state"));
  };
  for (std::int64_t step : {300, 0, 150, 42, 299}) {
    const auto s = state_at(step);
    const auto& frame = recorded.expected.frames[static_cast<std::size_t>(step)];
    ASSERT_EQ(s["step"], frame.step);
    for (std::size_t i = 0; i < frame.uavs.size(); ++i) {
      const auto& u = frame.uavs[i];
      EXPECT_DOUBLE_EQ(s["uavs"][i][0].get<double>(), std::round(u.x * record::kMetresPerUnit * 1000) / 1000);
      EXPECT_DOUBLE_EQ(s["uavs"][i][1].get<double>(), std::round(u.y * record::kMetresPerUnit * 1000) / 1000);
      EXPECT_EQ(s["uavs"][i][4].get<int>() & ~record::kBroadcast, u.flags & ~record::kBroadcast);
      EXPECT_EQ(s["uavs"][i][6], u.parent);
      EXPECT_EQ(s["uavs"][i][7], -1) << "a recording has no link ages";
    }
  }
  const auto end = state_at(1 << 30);
  EXPECT_DOUBLE_EQ(end["covered"].get<double>(), recorded.covered_fraction);
  // The heatmap at the end holds every counted visit.
  const auto heat = json::parse(hub.snapshot().at("heatmap"));
  int visits = 0;
  for (int v : heat["visits"]) visits += std::max(v, 0);
  std::size_t counted = 0;
  for (const auto& f : recorded.expected.frames) counted += f.counted_cells.size();
  EXPECT_EQ(static_cast<std::size_t>(visits), counted);

  auto form = c.Post("/api/control", "{\"play\":true}", "text/plain");  // what a cross-site form can send
  ASSERT_TRUE(form);
  EXPECT_EQ(form->status, 415);
  for (const auto* bad : {"not json", "[1]", "{\"speed\":0}", "{\"play\":3}", "{\"seek\":\"x\"}"}) {
    auto res = c.Post("/api/control", bad, "application/json");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 400) << bad;
    EXPECT_NE(res->body.find("error"), std::string::npos);
  }
}

TEST(Replay, PlaysForwardAndStopsAtTheEnd) {
  const auto recorded = testing_support::short_run(100);
  EventHub hub;
  Replay replay(record::decode(recorded.bytes), json::object(), hub, 200);  // 100 frames in 0.05 s
  std::atomic<bool> stop{false};
  std::thread player([&] { replay.run(stop, 50); });
  for (int i = 0; i < 100 && json::parse(hub.snapshot().at("replay"))["playing"]; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  stop = true;
  player.join();
  const auto status = json::parse(hub.snapshot().at("replay"));
  EXPECT_FALSE(status["playing"]);
  EXPECT_EQ(status["step"], 100);
  EXPECT_EQ(json::parse(hub.snapshot().at("state"))["step"], 100);
}

}  // namespace
}  // namespace swarmsweep::monitor
