#include "swarmsweep/config/app.hpp"

#include "swarmsweep/config/file_check.hpp"
#include "swarmsweep/controllers/controller_factory.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <limits>

namespace swarmsweep::config {

void ScenarioOptions::add_to(CLI::App& app, bool with_domain) {
  app.add_option("--config", config_file, "scenario YAML file (default: the paper's setup)")->check(regular_file());
  std::string names;
  for (const auto& name : controllers::available_approaches()) names += (names.empty() ? "" : " | ") + name;
  app.add_option("--approach", approach, names);
  app.add_option("--seed", seed, "run seed")->transform(unsigned_integer());
  app.add_option("--agents", agents, "number of UAVs")->transform(whole_number_in(1, 10000));
  if (with_domain) app.add_option("--domain", domain, "DDS domain of the run")->transform(whole_number_in(0, 232));
  app.add_option("--real-ids", real_ids, "hardware in the loop: these agents fly real autopilots (added to hil.vehicles, "
                                         "each starting where the simulator would start it)")
      ->delimiter(',')
      ->transform(whole_number_in(0, 9999));
}

void ProcessOptions::add_to(CLI::App& app, bool with_dds_profile) {
  app.add_option("--log-file", log_file, "log to this file as well as stderr");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");
  if (with_dds_profile) {
    app.add_option("--dds-profile", dds_profile, "Fast DDS XML profile file (or $SWARMSWEEP_DDS_PROFILE)");
  }
}

namespace {
std::atomic<bool> g_stop{false};
void on_stop_signal(int) { g_stop = true; }
}  // namespace

const std::atomic<bool>& install_stop_handler() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  return g_stop;
}

Scenario ScenarioOptions::load() const {
  Scenario s = load_scenario(config_file);
  if (approach) s.approach = *approach;
  if (seed) s.seed = *seed;
  if (agents) s.agents = *agents;
  if (domain) s.lockstep.domain = *domain;
  for (int id : real_ids) {
    if (!s.hil.real(id)) s.hil.vehicles.push_back({id, std::nullopt, std::nullopt, std::nullopt});
  }
  validate(s);
  return s;
}

std::shared_ptr<spdlog::logger> setup_logging(const std::string& name, const std::string& log_file,
                                              const std::string& level) {
  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stderr_sink_mt>()};
  if (!log_file.empty()) {
    const auto parent = std::filesystem::path(log_file).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file, true));
  }
  auto logger = std::make_shared<spdlog::logger>(name, sinks.begin(), sinks.end());
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") {
    throw ConfigError("--log-level: unknown level '" + level + "' (trace, debug, info, warn, error, off)");
  }
  logger->set_level(lvl);
  logger->flush_on(spdlog::level::trace);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  spdlog::set_default_logger(logger);
  return logger;
}

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const std::string& program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::string why = e.what();
    std::replace(why.begin(), why.end(), '\n', ' ');
    std::cerr << program << ": " << why << " (see --help)\n";
    return 2;
  }
  return std::nullopt;
}

namespace {
// A whole string that reads as a double, or nullopt.
std::optional<double> number_in(const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [at, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || at != end || text.empty()) return std::nullopt;
  return value;
}

CLI::Validator number_check(const std::string& name, const std::function<bool(double)>& good) {
  return CLI::Validator(
      [name, good](std::string& text) -> std::string {
        const auto value = number_in(text);
        return value && std::isfinite(*value) && good(*value) ? "" : "must be " + name + ", got '" + text + "'";
      },
      "", name);
}
}  // namespace

CLI::Validator finite_number() {
  return number_check("a finite number", [](double) { return true; });
}

CLI::Validator positive_number() {
  return number_check("a positive number", [](double v) { return v > 0; });
}

CLI::Validator non_negative_number() {
  return number_check("a number >= 0", [](double v) { return v >= 0; });
}

CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [at, error] = std::from_chars(text.data(), end, value);
        if (error == std::errc() && at == end && !text.empty()) {
          text = std::to_string(value);  // decimal: CLI11 itself would read 010 as octal 8
          return "";
        }
        return "must be a whole number from 0 to " + std::to_string(std::numeric_limits<std::uint64_t>::max()) +
               ", got '" + text + "'";
      },
      "", "unsigned integer");
}

CLI::Validator whole_number_in(long long lo, long long hi) {
  const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        // Spaces around it (--real-ids "1, 2") and a plus sign are fine, as they were for CLI11.
        const auto first = text.find_first_not_of(" \t"), last = text.find_last_not_of(" \t");
        std::string digits = first == std::string::npos ? "" : text.substr(first, last - first + 1);
        if (digits.size() > 1 && digits[0] == '+') digits.erase(0, 1);
        long long value = 0;
        const char* end = digits.data() + digits.size();
        const auto [at, error] = std::from_chars(digits.data(), end, value);
        if (error == std::errc() && at == end && !digits.empty() && value >= lo && value <= hi) {
          text = std::to_string(value);
          return "";
        }
        return "must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + text + "'";
      },
      "INT in " + range, "whole number in " + range);
}

CLI::Validator regular_file() {
  return CLI::Validator(
      [](std::string& path) { return regular_file_problem(path); },
      "FILE", "regular file");
}

int run_main(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const ConfigError& e) {
    std::cerr << program << ": " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace swarmsweep::config
