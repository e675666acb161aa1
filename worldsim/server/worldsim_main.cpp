// worldsim: the lockstep world simulator over DDS.
#include "lockstep_server.hpp"

#include "swarmsweep/config/app.hpp"
#include "swarmsweep/config/same_libm.hpp"
#include "swarmsweep/controllers/controller_factory.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/report/run_folder.hpp"
#include "swarmsweep/world/coverage_run.hpp"
#include "swarmsweepPubSubTypes.h"

#include <iostream>

using namespace swarmsweep;

int main(int argc, char** argv) {
  swarmsweep::config::use_the_libm_every_cpu_has(argv);
  return config::run_main("worldsim", [&] {
    CLI::App app{"The lockstep world simulator: steps the world with every agent process over DDS."};
    config::ScenarioOptions options;
    options.add_to(app, true);
    std::string out_dir;
    app.add_option("--out", out_dir, "write the run folder here too, whether or not a monitor is alive");
    bool no_plots = false;
    app.add_flag("--no-plots", no_plots, "with --out: write the data files of the run folder, not its PNGs");
    config::ProcessOptions process;
    process.add_to(app, true);
    bool free_run = false;
    app.add_flag("--free-run", free_run, "step on the wall clock at the control rate (not reproducible)");
    std::string print_key;
    app.add_option("--print", print_key,
                   "check the scenario, print one of its values and exit; step-bytes: the serialised sizes of a "
                   "step's sensor sample and of its answer")
        ->check(CLI::IsMember({"agents", "approach", "seed", "domain", "step-bytes"}));
    if (const auto code = config::parse_command_line(app, argc, argv, "worldsim")) return *code;
    auto scenario = options.load();
    if (free_run) scenario.lockstep.free_running = true;
    try {
      controllers::require_available(scenario.approach);
    } catch (const std::invalid_argument& e) {
      throw config::ConfigError(e.what());
    }
    world::start_poses(scenario);  // a start that does not fit the arena is refused before any agent is launched
    auto log = config::setup_logging("worldsim", process.log_file, process.log_level);  // --print checks the level too
    if (!print_key.empty()) {
      if (print_key == "agents") std::cout << scenario.agents << '\n';
      if (print_key == "approach") std::cout << scenario.approach << '\n';
      if (print_key == "seed") std::cout << scenario.seed << '\n';
      if (print_key == "domain") std::cout << scenario.lockstep.domain << '\n';
      if (print_key == "step-bytes") {
        std::cout << msg::SensorStepPubSubType().m_typeSize << ' ' << msg::CommandStepPubSubType().m_typeSize << '\n';
      }
      return 0;
    }
    swarmsweep::dds::load_profiles(process.dds_profile);
    const auto& g_stop = config::install_stop_handler();

    log->info("world: {} agents, approach {}, seed {}, domain {}", scenario.agents, scenario.approach,
              scenario.seed, scenario.lockstep.domain);
    server::LockstepServer server(scenario, log);
    const auto record = server.run(
        [&](const server::LockstepProgress& p) {
          if (p.step % (scenario.lockstep.progress_every_steps * 10) == 0) {
            log->info("step {:6d}  t {:7.1f} s  covered {:5.1f} %  {:6.0f} steps/s  {} live", p.step, p.time_s,
                      100 * p.covered_fraction, p.steps_per_s, p.live_agents);
          }
        },
        g_stop);
    if (g_stop) log->warn("interrupted at step {}", record.steps);
    const auto& t = server.timing();
    if (!t.error.empty() && record.steps == 0) {  // nothing to report
      log->error("{}", t.error);
      return 1;
    }
    auto metrics = report::metrics_json(record);
    metrics["timing"] = {{"wall_s", t.wall_s}, {"steps_per_s", t.steps_per_s}, {"join_wall_s", t.join_wall_s},
                         {"resends", t.resends}, {"backend", "dds"}, {"over_local_link", t.over_local_link}};
    if (const auto hil = server.hil_report(); !hil.is_null()) metrics["hil"] = hil;
    if (!t.error.empty()) metrics["ended_early"] = t.error;  // the metrics are of the steps before it
    else if (t.interrupted) metrics["ended_early"] = "interrupted";
    log->info("{}", report::summary_line(metrics));
    log->info("lockstep: {} steps in {:.2f} s = {:.0f} steps/s ({} re-sends)", record.steps, t.wall_s,
              t.steps_per_s, t.resends);
    if (!out_dir.empty()) {
      report::write_run_folder(out_dir, metrics, record.cells, record.coverage, !no_plots, record.recording);
      log->info("run folder {}", out_dir);
    }
    if (!server.publish_result(record, metrics, g_stop)) {
      log->info("no monitor acknowledged the result within {} s", scenario.lockstep.linger_s);
    }
    // A run that never stepped is a failure, whatever was written.
    std::string failure;
    if (!t.error.empty()) failure = t.error;
    else if (t.joined == 0 && !g_stop) failure = "no agent joined within lockstep.join_timeout_s";
    else if (record.steps == 0 && !g_stop) failure = "the world never completed a step: every agent failed at step 0 (see above)";
    if (!failure.empty()) {
      log->error("{}", failure);
      return 1;
    }
    return g_stop ? 130 : 0;
  });
}
