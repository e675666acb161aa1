// agent_replay: feeds a real-backend step log (agent --step-log) back into the same controller
// offline and checks that it gives the same command at every step, bit for bit.
#include "step_log.hpp"
#include "vehicle_run.hpp"
#include "swarmsweep/config/app.hpp"
#include "swarmsweep/config/same_libm.hpp"
#include "swarmsweep/sim/sim_agent.hpp"

#include <spdlog/sinks/null_sink.h>

#include <fstream>
#include <iostream>

using namespace swarmsweep;

int main(int argc, char** argv) {
  swarmsweep::config::use_the_libm_every_cpu_has(argv);
  return config::run_main("agent_replay", [&] {
    CLI::App app{"Replays an agent's step log (agent --backend mavlink --step-log) into its controller and compares the commands."};
    std::string path;
    config::ScenarioOptions options;
    options.add_to(app, false);
    app.add_option("step_log", path, "the step log (JSON lines)")->required()->check(config::regular_file());
    if (const auto code = config::parse_command_line(app, argc, argv, "agent_replay")) return *code;
    std::ifstream in(path);
    std::string line;
    if (!std::getline(in, line)) throw config::ConfigError(path + ": empty step log");
    nlohmann::json header;
    try {
      header = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      throw config::ConfigError(path + ": the first line is not a step-log header");
    }
    if (!header.contains("swarmsweep_step_log")) throw config::ConfigError(path + ": not a swarmsweep step log");
    auto scenario = options.load();
    const int id = header.at("agent_id");
    const std::string approach = header.at("approach");
    const std::uint64_t seed = header.at("seed");
    sim::SimAgent agent(id, approach, scenario.controllers, seed,
                        std::make_shared<spdlog::logger>("replay", std::make_shared<spdlog::sinks::null_sink_mt>()),
                        vehicle::offered_devices(scenario.vehicle.devices),
                        "mavlink");
    std::size_t steps = 0;
    for (std::size_t number = 2; std::getline(in, line); ++number) {
      nlohmann::json record;
      try {
        record = nlohmann::json::parse(line);
      } catch (const nlohmann::json::exception&) {
        std::cerr << "agent_replay: " << path << ":" << number << ": not JSON (a log cut short?); stopping there\n";
        break;
      }
      const auto bundle = record.at("bundle").get<protocol::SensorBundle>();
      const auto logged = record.at("command").get<protocol::Command>();
      const auto replayed = agent.step(bundle);
      // Compared as JSON: non-finite values are strings there, so a NaN command equals itself.
      if (nlohmann::json(replayed) != nlohmann::json(logged)) {
        std::cout << "differs at step " << bundle.step << " (line " << number << "): logged "
                  << nlohmann::json(logged).dump() << ", replayed " << nlohmann::json(replayed).dump() << '\n';
        return 1;
      }
      ++steps;
    }
    std::cout << approach << " agent " << id << ": " << steps << " steps replayed, every command identical\n";
    return steps > 0 ? 0 : 1;
  });
}
