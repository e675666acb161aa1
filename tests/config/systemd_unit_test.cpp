// The companion computer's systemd unit (deploy/systemd/swarmsweep-agent@.service) must wait out
// the longest landing before it kills the agent, and never restart an agent whose flight ended.
// systemd is not PID 1 where the tests run (a container), so `systemctl stop` cannot be tried
// here: the unit is read as systemd reads it (docs/SAFETY.md says so), and, where
// systemd-analyze is installed, checked by it for keys it would ignore.
#include "swarmsweep/config/scenario.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace swarmsweep::config {
namespace {

const std::filesystem::path kUnit = std::filesystem::path(SWARMSWEEP_SOURCE_DIR) / "deploy/systemd/swarmsweep-agent@.service";
constexpr double kShutdownMarginS = 10;  // at least this beyond the landing, for the agent's own shutdown

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The [Service] section's assignments; the last one of a key wins, as in systemd.
std::map<std::string, std::string> service_keys(const std::string& unit) {
  std::map<std::string, std::string> keys;
  std::istringstream in(unit);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    if (line[0] == '[') {
      section = line;
      continue;
    }
    const auto eq = line.find('=');
    if (section == "[Service]" && eq != std::string::npos) keys[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return keys;
}

// The longest landing the agent may take: land_timeout_s, which the config keeps at or above the
// sum of its stages; the larger of the defaults and the scenario the unit's env file names.
double landing_bound_s() {
  const VehicleParams defaults;
  const VehicleParams paper = load_scenario((std::filesystem::path(SWARMSWEEP_SOURCE_DIR) / "deploy/configs/paper.yaml").string()).vehicle;
  double bound = 0;
  for (const auto& v : {defaults, paper}) {
    bound = std::max({bound, v.land_timeout_s, v.land_command_timeout_s + v.land_mode_timeout_s + v.land_descent_timeout_s});
  }
  return bound;
}

// What is wrong with `unit` for a vehicle whose landing takes up to `landing_s`; empty if nothing.
std::vector<std::string> unit_problems(const std::string& unit, double landing_s) {
  std::vector<std::string> problems;
  auto keys = service_keys(unit);
  const std::string stop = keys["TimeoutStopSec"];
  std::size_t used = 0;
  double stop_s = -1;
  try {
    stop_s = std::stod(stop, &used);
  } catch (const std::exception&) {
  }
  if (stop_s < 0 || (used != stop.size() && stop.substr(used) != "s")) {
    problems.push_back("TimeoutStopSec '" + stop + "' is not whole seconds");
  } else if (stop_s < landing_s + kShutdownMarginS) {
    problems.push_back("TimeoutStopSec " + stop + " is not " + std::to_string(kShutdownMarginS) + " s beyond the landing's " +
                       std::to_string(landing_s) + " s");
  }
  if (keys["KillSignal"] != "SIGINT" && keys["KillSignal"] != "SIGTERM") {
    problems.push_back("KillSignal '" + keys["KillSignal"] + "' does not land the vehicle (SIGINT or SIGTERM does)");
  }
  if (!keys["Restart"].empty() && keys["Restart"] != "no") {
    problems.push_back("Restart=" + keys["Restart"] + " can restart an agent whose flight ended");
  }
  return problems;
}

TEST(SystemdUnit, TheLandingBoundHoldsEveryStage) {
  const VehicleParams d;
  EXPECT_DOUBLE_EQ(landing_bound_s(), d.land_timeout_s);
  EXPECT_GE(d.land_timeout_s, d.land_command_timeout_s + d.land_mode_timeout_s + d.land_descent_timeout_s);
}

TEST(SystemdUnit, TheShippedUnitWaitsOutTheLandingAndNeverRestarts) {
  ASSERT_TRUE(std::filesystem::exists(kUnit)) << kUnit;
  const auto problems = unit_problems(read(kUnit), landing_bound_s());
  for (const auto& p : problems) ADD_FAILURE() << p;
  EXPECT_TRUE(problems.empty());
}

TEST(SystemdUnit, TheUnitOfIssue34IsRefused) {
  // The unit as it was: SIGKILL 15 s into a landing, and a landed agent that exited 1 restarted.
  const std::string old_unit = "[Service]\nKillSignal=SIGINT\nTimeoutStopSec=15\nRestart=on-failure\nRestartSec=5\n";
  const auto problems = unit_problems(old_unit, 60);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("TimeoutStopSec 15"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("Restart=on-failure"), std::string::npos) << problems[1];
  EXPECT_EQ(unit_problems("[Service]\nKillSignal=SIGINT\nTimeoutStopSec=1min\n", 60).size(), 1u) << "not whole seconds";
  EXPECT_EQ(unit_problems("[Service]\nKillSignal=SIGKILL\nTimeoutStopSec=90s\n", 60).size(), 1u);
  EXPECT_TRUE(unit_problems("[Service]\nKillSignal=SIGINT\nTimeoutStopSec=70s\nRestart=no\n", 60).empty());
  EXPECT_EQ(unit_problems("[Unit]\nTimeoutStopSec=90\n[Service]\nKillSignal=SIGINT\n", 60).size(), 1u)
      << "a key outside [Service] does not count";
}

TEST(SystemdUnit, SystemdAnalyzeFindsNothingToIgnore) {
  if (!std::filesystem::exists("/usr/bin/systemd-analyze")) GTEST_SKIP() << "systemd-analyze is not installed";
  const auto dir = std::filesystem::temp_directory_path() / ("swarmsweep_unit_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kUnit, dir / kUnit.filename(), std::filesystem::copy_options::overwrite_existing);
  const std::string command = "/usr/bin/systemd-analyze verify " + (dir / "swarmsweep-agent@3.service").string() + " 2>&1";
  std::string output;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, p)) output += buffer;
    ::pclose(p);
  }
  std::filesystem::remove_all(dir);
  EXPECT_EQ(output, "") << "systemd would ignore or warn about these lines";
}

}  // namespace
}  // namespace swarmsweep::config
