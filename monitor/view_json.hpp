// The JSON the web page receives, one shape for live runs and replays:
//   setup   {"mode": "live"|"replay", "header": recording header, ...replay extras}
//   state   {"step","t","covered","sps","live","total","uavs":[[x,y,z,yaw,flags,range_m,parent,link_ms],...]}
//           (link_ms: a real vehicle's telemetry age, -1 for a simulated UAV and in replays)
//   heatmap {"step","visits":[...]} (row-major grid, -1 outside the arena)
//   end     the run's metrics.json
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace swarmsweep::monitor {

struct UavView {
  double x = 0, y = 0, z = 0, yaw = 0;
  int flags = 0;  // record::UavFlags
  double range_m = 0;
  int parent = -1;
  int link_ms = -1;  // hardware in the loop: a real vehicle's telemetry age; -1 simulated or unknown
};

struct StateView {
  std::int64_t step = 0;
  double time_s = 0, covered = 0, steps_per_s = 0;
  int live = 0, total = 0;
  std::vector<UavView> uavs;
};

std::string state_json(const StateView& s);
std::string heatmap_json(std::int64_t step, const std::vector<std::int32_t>& visits);

}  // namespace swarmsweep::monitor
