// Where a SoNS's sampling line has been, and when, on a grid in the brain's odometry frame
// (sons-arw: new headings are biased towards ground swept least recently).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <unordered_map>

namespace swarmsweep::controllers {

class SweptMemory {
 public:
  // Ground swept horizon_s ago is worth `revisit` of ground never swept.
  SweptMemory(double cell_m, double horizon_s, double revisit = 1);
  void mark(const Eigen::Vector2d& p, double time_s);
  // 1 for ground never swept, rising from 0 just after a sweep to `revisit` after horizon_s.
  double freshness(const Eigen::Vector2d& p, double time_s) const;
  std::size_t cells() const { return last_.size(); }
  // The cell p is in, and freshness() of a cell.
  std::int64_t key(const Eigen::Vector2d& p) const;
  double freshness_of(std::int64_t cell, double time_s) const;

 private:

  double cell_m_, horizon_s_, revisit_;
  std::unordered_map<std::int64_t, double> last_;  // cell -> time last swept
};

}  // namespace swarmsweep::controllers
