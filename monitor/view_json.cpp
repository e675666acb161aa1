#include "view_json.hpp"

#include <cmath>

namespace swarmsweep::monitor {

namespace {
double mm(double v) { return std::round(v * 1000) / 1000; }
}  // namespace

std::string state_json(const StateView& s) {
  nlohmann::json uavs = nlohmann::json::array();
  for (const auto& u : s.uavs) {
    uavs.push_back({mm(u.x), mm(u.y), mm(u.z), std::round(u.yaw * 1e4) / 1e4, u.flags, u.range_m, u.parent,
                    u.link_ms});
  }
  return nlohmann::json{{"step", s.step}, {"t", s.time_s},   {"covered", s.covered}, {"sps", std::round(s.steps_per_s)},
                        {"live", s.live}, {"total", s.total}, {"uavs", uavs}}
      .dump();
}

std::string heatmap_json(std::int64_t step, const std::vector<std::int32_t>& visits) {
  return nlohmann::json{{"step", step}, {"visits", visits}}.dump();
}

}  // namespace swarmsweep::monitor
