#pragma once

#include <Eigen/Core>
#include <vector>

namespace swarmsweep::hal {

// Other UAVs close enough to collide with, as body-frame relative positions (m).
class ObstacleSensor {
 public:
  virtual ~ObstacleSensor() = default;
  virtual const std::vector<Eigen::Vector3d>& obstacles() const = 0;
};

}  // namespace swarmsweep::hal
