// A finished run's record on the wire (topic swarmsweep/result) and back.
#pragma once

#include "swarmsweep.h"
#include "swarmsweep/world/coverage_run.hpp"

#include <nlohmann/json.hpp>

namespace swarmsweep::report {

msg::RunResult to_wire(const nlohmann::json& metrics, const world::RunRecord& record);

struct ReceivedResult {
  nlohmann::json metrics;
  std::vector<world::CellVisit> cells;
  std::vector<world::CoverageSample> coverage;
  std::vector<std::uint8_t> recording;
};
ReceivedResult from_wire(const msg::RunResult& result);

}  // namespace swarmsweep::report
