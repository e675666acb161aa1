// monitor: shows a running coverage run and writes its run folder when it ends; with --http it
// also serves a live web view of the run, and with --replay it serves a finished run's recording.
#include "live_view.hpp"
#include "replay.hpp"
#include "run_monitor.hpp"
#include "vehicle_view.hpp"
#include "web_server.hpp"

#include "swarmsweep/config/app.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/report/run_folder.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>

using namespace swarmsweep;

namespace {
// Starts the web page's server, says where it is, or throws with the reason.
std::unique_ptr<monitor::WebServer> serve(monitor::EventHub& hub, const std::string& host, int port,
                                          const std::shared_ptr<spdlog::logger>& log) {
  auto server = std::make_unique<monitor::WebServer>(hub, monitor::default_web_dir(), log);
  const int bound = server->start(host, port);
  std::cout << "web view: http://" << (host == "0.0.0.0" ? "localhost" : host) << ":" << bound << "/" << std::endl;
  return server;
}

int replay_main(const std::string& run_dir, const std::string& host, int port, double speed,
                const std::shared_ptr<spdlog::logger>& log) {
  const std::filesystem::path dir(run_dir);
  if (!std::filesystem::exists(dir / record::kFileName)) {
    throw config::ConfigError(run_dir + " has no " + record::kFileName + " (recorded runs only)");
  }
  nlohmann::json metrics = nlohmann::json::object();
  if (std::ifstream in(dir / "metrics.json"); in) {
    try {
      metrics = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw config::ConfigError((dir / "metrics.json").string() + ": " + e.what());
    }
  }
  auto recording = record::read_file(dir / record::kFileName);
  log->info("replaying {}: {} frames of {} UAVs", run_dir, recording.frames.size(), recording.header.agents);
  monitor::EventHub hub;
  monitor::Replay replay(std::move(recording), metrics, hub, speed);
  auto server = serve(hub, host, port, log);
  server->on_control([&](const std::string& body) { return replay.control(body); });
  replay.run(config::install_stop_handler());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  return config::run_main("monitor", [&] {
    CLI::App app{"Watches a swarmsweep run over DDS, shows its progress and writes its run folder."};
    int domain = 0;
    std::string out_dir;
    double timeout_s = 3600, every_s = 1.0;
    app.add_option("--domain", domain, "DDS domain of the run")->transform(config::whole_number_in(0, 232));
    app.add_option("--out", out_dir, "run folder (default runs/<date-time>-<approach>-<seed>)");
    app.add_option("--timeout-s", timeout_s, "give up after this long without a result (0 = never)")
        ->check(config::non_negative_number());
    app.add_option("--every-s", every_s, "seconds between progress lines")->check(config::positive_number());
    std::optional<int> http_port;
    app.add_option("--http", http_port, "serve the web view on this port (0 = any free port)")->transform(config::whole_number_in(0, 65535));
    std::string http_host = "0.0.0.0";
    app.add_option("--http-host", http_host, "address the web view listens on");
    double linger_s = 2;
    app.add_option("--http-linger-s", linger_s, "keep serving this long after the run ends")->check(config::non_negative_number());
    std::string replay_dir;
    app.add_option("--replay", replay_dir, "serve this run folder's recording instead of watching DDS (needs --http)")
        ->check(CLI::ExistingDirectory);
    int vehicles = 0;
    app.add_option("--vehicles", vehicles, "watch N real vehicles (agent --backend mavlink) instead of a run (needs --http)")
        ->transform(config::whole_number_in(1, 999));
    double replay_speed = 10;
    app.add_option("--replay-speed", replay_speed, "replay speed, times real time")
        ->check(config::finite_number())
        ->check(CLI::Range(0.01, 10000.0));
    bool no_recording = false;
    app.add_flag("--no-recording", no_recording, "do not write recording.bin.gz (the replay) into the run folder");
    bool no_plots = false;
    app.add_flag("--no-plots", no_plots, "write the run folder's data files but not heatmap.png and coverage.png");
    config::ProcessOptions process;
    process.add_to(app, true);
    if (const auto code = config::parse_command_line(app, argc, argv, "monitor")) return *code;
    auto log = config::setup_logging("monitor", process.log_file, process.log_level);
    if (!replay_dir.empty()) {
      if (!http_port) throw config::ConfigError("--replay needs --http PORT");
      return replay_main(replay_dir, http_host, *http_port, replay_speed, log);
    }
    swarmsweep::dds::load_profiles(process.dds_profile);
    const auto& g_stop = config::install_stop_handler();

    if (vehicles > 0) {
      if (!http_port) throw config::ConfigError("--vehicles needs --http PORT");
      swarmsweep::dds::Participant participant(domain, "swarmsweep-monitor");  // no run to wait for
      monitor::EventHub hub;
      monitor::VehicleView view(participant, hub, vehicles);
      auto server = serve(hub, http_host, *http_port, log);
      log->info("watching {} vehicles on domain {} (Ctrl-C to stop)", vehicles, domain);
      view.run(g_stop);
      return 0;
    }
    monitor::RunMonitor mon(domain, log);
    monitor::EventHub hub;
    std::unique_ptr<monitor::LiveView> live;
    std::unique_ptr<monitor::WebServer> server;
    if (http_port) {
      live = std::make_unique<monitor::LiveView>(mon.participant(), hub);
      server = serve(hub, http_host, *http_port, log);
    }
    log->info("monitoring domain {}", domain);
    auto result = mon.wait(
        [&](const monitor::ProgressView& p) {
          log->info("step {:6d}  t {:7.1f} s  covered {:5.1f} %  {:6.0f} steps/s  agents {}/{}", p.step, p.time_s,
                    100 * p.covered_fraction, p.steps_per_s, p.live_agents, p.total_agents);
        },
        every_s, timeout_s, g_stop);
    if (!result) {
      if (g_stop) log->error("interrupted before the run ended");
      else if (mon.world_lost()) {
        log->error("lost the world simulator on domain {} (its DDS participant is gone) after step {}, "
                   "before its result",
                   domain, mon.last_step());
      } else log->error("no result after {} s: is a world simulator running on domain {}?", timeout_s, domain);
      return 1;
    }
    const auto& metrics = result->metrics;
    const auto dir = out_dir.empty() ? report::default_run_dir(metrics["approach"].get<std::string>(),
                                                               metrics["seed"].get<std::uint64_t>())
                                     : std::filesystem::path(out_dir);
    report::write_run_folder(dir, metrics, result->cells, result->coverage, !no_plots,
                             no_recording ? std::vector<std::uint8_t>{} : result->recording);
    mon.acknowledge(metrics["steps"].get<std::int64_t>());
    std::cout << report::summary_line(metrics) << '\n' << "run folder: " << dir.string() << '\n';
    if (server) {
      hub.publish("end", metrics.dump());
      hub.close();
      if (!no_recording && !result->recording.empty()) {
        std::cout << "watch it again: " << argv[0] << " --replay " << dir.string() << " --http " << *http_port << std::endl;
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(linger_s));
      live.reset();
    }
    return 0;
  });
}
