// What every swarmsweep executable shares on its command line: the scenario file, overrides of
// its most used keys, and logging.
#pragma once

#include "swarmsweep/config/scenario.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/logger.h>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarmsweep::config {

struct ScenarioOptions {
  std::string config_file;
  std::optional<std::string> approach;
  std::optional<std::uint64_t> seed;
  std::optional<int> agents;
  std::optional<int> domain;
  std::vector<int> real_ids;  // added to hil.vehicles (without a pose) unless listed there

  void add_to(CLI::App& app, bool with_domain);
  // Loads the file and applies the overrides; throws ConfigError.
  Scenario load() const;
};

// Logging and middleware options every process takes.
struct ProcessOptions {
  std::string log_file;
  std::string log_level = "info";
  std::string dds_profile;

  void add_to(CLI::App& app, bool with_dds_profile);
};

// SIGINT and SIGTERM set the returned flag, for a clean shutdown.
const std::atomic<bool>& install_stop_handler();

// Logs to stderr (and to `log_file` when given), flushing every line so nothing is lost when the
// process is killed.
std::shared_ptr<spdlog::logger> setup_logging(const std::string& name, const std::string& log_file,
                                              const std::string& level);

// Runs `body`, turning any exception into one line on stderr and exit code 1 (2 for bad usage).
int run_main(const std::string& program, const std::function<int()>& body);

// Parses the command line: nullopt to go on, or the exit code. --help prints the usage (0); a bad
// option or value prints one line, "<program>: <why> (see --help)" (2).
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const std::string& program);

// Value checks that CLI11's own do not make: its number checks let NaN and infinity through, an
// unsigned option reads "-1" as 2^64 - 1 (and "010" as octal 8), and its range errors print DBL_MAX
// in full. unsigned_integer rewrites the value in decimal: give it with ->transform().
CLI::Validator finite_number();
CLI::Validator positive_number();
CLI::Validator non_negative_number();
CLI::Validator unsigned_integer();
// A whole number lo..hi, rewritten in decimal (CLI11 reads "010" as 8 and "0x10" as 16); give it
// with ->transform(). CLI11's own range check says "Value ten not in range".
CLI::Validator whole_number_in(long long lo, long long hi);
// An existing regular file: CLI11's ExistingFile lets a FIFO through, whose read blocks for ever.
CLI::Validator regular_file();

}  // namespace swarmsweep::config
