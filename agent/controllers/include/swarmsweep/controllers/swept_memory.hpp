// Where a SoNS's sampling line has been, and when, on a grid in the brain's odometry frame
// (sons-arw: new headings are biased towards ground swept least recently).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <unordered_map>

namespace swarmsweep::controllers {

class SweptMemory {
 public:
  SweptMemory(double cell_m, double horizon_s);
  void mark(const Eigen::Vector2d& p, double time_s);
  // 1 for ground never swept, rising from 0 just after a sweep to 1 after horizon_s.
  double freshness(const Eigen::Vector2d& p, double time_s) const;
  std::size_t cells() const { return last_.size(); }

 private:
  std::int64_t key(const Eigen::Vector2d& p) const;

  double cell_m_, horizon_s_;
  std::unordered_map<std::int64_t, double> last_;  // cell -> time last swept
};

}  // namespace swarmsweep::controllers
