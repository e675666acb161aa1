// The real backend's per-step record, one JSON line per control step: the sensor bundle the
// controller saw and the command it gave. agent_replay feeds the bundles to the same controller
// offline and checks that it gives the same commands.
#pragma once

#include "swarmsweep/protocol/step_data.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <limits>
#include <string>

namespace swarmsweep::protocol {
void to_json(nlohmann::json& j, const SensorBundle& b);
void from_json(const nlohmann::json& j, SensorBundle& b);
void to_json(nlohmann::json& j, const Command& c);
void from_json(const nlohmann::json& j, Command& c);
}  // namespace swarmsweep::protocol

namespace swarmsweep::vehicle {

class StepLog {
 public:
  // The first line is a header naming the agent, approach and seed (what a replay needs).
  StepLog(const std::string& path, int agent_id, const std::string& approach, std::uint64_t seed);
  // formation_error_m: the SoNS controller's distance from its place (controllers::Telemetry),
  // written only when finite; a replay does not read it.
  void write(const protocol::SensorBundle& bundle, const protocol::Command& command, const std::string& phase,
             double formation_error_m = std::numeric_limits<double>::quiet_NaN());

 private:
  std::ofstream out_;
  std::string path_;
};

}  // namespace swarmsweep::vehicle
