#include "swarmsweep/controllers/swept_memory.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::controllers {

SweptMemory::SweptMemory(double cell_m, double horizon_s, double revisit)
    : cell_m_(cell_m), horizon_s_(horizon_s), revisit_(revisit) {}

std::int64_t SweptMemory::key(const Eigen::Vector2d& p) const {
  const auto cx = static_cast<std::int64_t>(std::floor(p.x() / cell_m_));
  const auto cy = static_cast<std::int64_t>(std::floor(p.y() / cell_m_));
  return cx * (std::int64_t{1} << 32) + (cy & 0xFFFFFFFF);
}

void SweptMemory::mark(const Eigen::Vector2d& p, double time_s) { last_[key(p)] = time_s; }

double SweptMemory::freshness(const Eigen::Vector2d& p, double time_s) const { return freshness_of(key(p), time_s); }

double SweptMemory::freshness_of(std::int64_t cell, double time_s) const {
  const auto it = last_.find(cell);
  if (it == last_.end()) return 1;
  return revisit_ * (horizon_s_ <= 0 ? 1 : std::clamp((time_s - it->second) / horizon_s_, 0.0, 1.0));
}

}  // namespace swarmsweep::controllers
