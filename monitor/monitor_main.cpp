// monitor: shows a running coverage run and writes its run folder when it ends.
#include "run_monitor.hpp"

#include "swarmsweep/config/app.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/report/run_folder.hpp"

#include <cstdio>
#include <iostream>

using namespace swarmsweep;

int main(int argc, char** argv) {
  return config::run_main("monitor", [&] {
    CLI::App app{"Watches a swarmsweep run over DDS, shows its progress and writes its run folder."};
    int domain = 0;
    std::string out_dir;
    double timeout_s = 3600, every_s = 1.0;
    app.add_option("--domain", domain, "DDS domain of the run")->check(CLI::Range(0, 232));
    app.add_option("--out", out_dir, "run folder (default runs/<date-time>-<approach>-<seed>)");
    app.add_option("--timeout-s", timeout_s, "give up after this long without a result (0 = never)")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--every-s", every_s, "seconds between progress lines")->check(CLI::PositiveNumber);
    bool no_plots = false;
    app.add_flag("--no-plots", no_plots, "write the run folder's data files but not heatmap.png and coverage.png");
    config::ProcessOptions process;
    process.add_to(app, true);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e);
    }
    auto log = config::setup_logging("monitor", process.log_file, process.log_level);
    swarmsweep::dds::load_profiles(process.dds_profile);
    const auto& g_stop = config::install_stop_handler();

    monitor::RunMonitor mon(domain, log);
    log->info("monitoring domain {}", domain);
    auto result = mon.wait(
        [&](const monitor::ProgressView& p) {
          log->info("step {:6d}  t {:7.1f} s  covered {:5.1f} %  {:6.0f} steps/s  agents {}/{}", p.step, p.time_s,
                    100 * p.covered_fraction, p.steps_per_s, p.live_agents, p.total_agents);
        },
        every_s, timeout_s, g_stop);
    if (!result) {
      if (g_stop) log->error("interrupted before the run ended");
      else log->error("no result after {} s: is a world simulator running on domain {}?", timeout_s, domain);
      return 1;
    }
    const auto& metrics = result->metrics;
    const auto dir = out_dir.empty() ? report::default_run_dir(metrics["approach"].get<std::string>(),
                                                               metrics["seed"].get<std::uint64_t>())
                                     : std::filesystem::path(out_dir);
    report::write_run_folder(dir, metrics, result->cells, result->coverage, !no_plots, result->recording);
    mon.acknowledge(metrics["steps"].get<std::int64_t>());
    std::cout << report::summary_line(metrics) << '\n' << "run folder: " << dir.string() << '\n';
    return 0;
  });
}
