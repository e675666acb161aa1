// One coverage run: the world from the scenario's start, stopped at full coverage (CCT) or at
// the time limit, with the paper's metrics recorded. Used alike by the DDS lockstep server and
// the in-process runner.
#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/world/hil_frame.hpp"
#include "swarmsweep/world/world.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swarmsweep::world {

struct CoverageSample {
  double time_s = 0;
  std::int64_t step = 0;
  double covered_fraction = 0;
};

struct CellVisit {
  double x = 0, y = 0;  // cell centre
  int visits = 0;
};

struct FailedAgent {
  int id = 0;
  std::int64_t step = 0;
  std::string reason;
};

struct RunRecord {
  std::string approach;
  std::uint64_t seed = 0;
  int agents = 0;
  double period_s = 0;
  double paper_step_s = 0;
  bool completed = false;
  std::optional<double> cct_s;
  std::optional<std::int64_t> cct_steps;
  double tcu = 0, lcu = 0;  // at CCT, or at the end of an incomplete run
  double covered_fraction = 0;
  std::int64_t setup_steps = 0;  // control steps before the first sampling (not recorded)
  std::int64_t steps = 0;        // recorded control steps
  double time_s = 0;
  FlightStats stats;
  std::vector<FailedAgent> failed;
  std::vector<CoverageSample> coverage;
  std::vector<CellVisit> cells;
  std::vector<std::uint8_t> recording;  // record::encode of every step, when the runner records
};

// Start poses for the scenario's approach (decentralised placement for the random walks); a real
// vehicle with a pose in the scenario's hil section starts there.
// Throws config::ConfigError, naming the key, when the start does not fit the arena.
std::vector<UavState> start_poses(const config::Scenario& s);
// Where real vehicle `id` stands in the arena when it arms.
ArenaPose hil_start_pose(const config::Scenario& s, int id);

class CoverageRun {
 public:
  explicit CoverageRun(const config::Scenario& scenario);

  World& world() { return world_; }
  const World& world() const { return world_; }
  bool finished() const;
  void advance(const std::vector<const protocol::Command*>& commands);
  void fail_agent(int id, const std::string& reason);
  bool failed(int id) const;
  RunRecord record() const;
  // Called after every world step, set-up steps included (recording, live view).
  std::function<void(const World&)> on_step;

 private:
  config::Scenario s_;
  World world_;
  std::int64_t max_steps_;
  std::vector<CoverageSample> coverage_;
  std::vector<FailedAgent> failed_;
  std::optional<std::int64_t> cct_steps_;
  std::optional<std::int64_t> record_start_;
  double tcu_ = 0, lcu_ = 0;
};

}  // namespace swarmsweep::world
