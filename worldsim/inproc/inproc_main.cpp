// inproc_run: one coverage run with every agent's controller in this process (no DDS).
#include "inprocess_runner.hpp"

#include "swarmsweep/config/app.hpp"
#include "swarmsweep/config/same_libm.hpp"
#include "swarmsweep/report/run_folder.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <iostream>

using namespace swarmsweep;

int main(int argc, char** argv) {
  swarmsweep::config::use_the_libm_every_cpu_has(argv);
  return config::run_main("inproc_run", [&] {
    CLI::App app{"Runs one coverage run with the world and every agent's controller in one process."};
    config::ScenarioOptions options;
    options.add_to(app, false);
    std::string out_dir;
    config::ProcessOptions process;
    process.add_to(app, false);
    bool quiet = false;
    std::string agent_log;
    app.add_option("--agent-log", agent_log, "log every agent's controller to this file");
    app.add_option("--out", out_dir, "run folder (default runs/<date-time>-<approach>-<seed>)");
    app.add_flag("--quiet", quiet, "no progress lines");
    bool no_plots = false;
    app.add_flag("--no-plots", no_plots, "write the run folder's data files but not heatmap.png and coverage.png");
    bool no_recording = false;
    app.add_flag("--no-recording", no_recording, "do not write recording.bin.gz (the replay) into the run folder");
    if (const auto code = config::parse_command_line(app, argc, argv, "inproc_run")) return *code;
    auto log = config::setup_logging("inproc", process.log_file, process.log_level);
    const auto scenario = options.load();
    const auto dir = out_dir.empty() ? report::default_run_dir(scenario.approach, scenario.seed) : std::filesystem::path(out_dir);
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    const auto progress = [&](const inproc::Progress& p) {
      if (!quiet) log->info("step {:6d}  t {:7.1f} s  covered {:5.1f} %  {:.0f} steps/s", p.step, p.time_s,
                            100 * p.covered_fraction, p.step / std::max(1e-9, elapsed()));
    };
    std::shared_ptr<spdlog::logger> agents;
    if (!agent_log.empty()) {
      agents = config::setup_logging("agents", agent_log, process.log_level);
      spdlog::set_default_logger(log);
    }
    const auto record = inproc::run_inprocess(scenario, progress, 500, agents, !no_recording);
    const double wall = elapsed();
    auto metrics = report::metrics_json(record);
    metrics["timing"] = {{"wall_s", wall}, {"steps_per_s", record.steps / std::max(1e-9, wall)}, {"backend", "inprocess"}};
    report::write_run_folder(dir, metrics, record.cells, record.coverage, !no_plots,
                             no_recording ? std::vector<std::uint8_t>{} : record.recording);
    std::cout << report::summary_line(metrics) << '\n' << "run folder: " << dir.string() << '\n';
    return 0;
  });
}
