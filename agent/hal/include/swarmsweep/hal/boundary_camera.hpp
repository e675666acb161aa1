#pragma once

#include <Eigen/Core>
#include <vector>

namespace swarmsweep::hal {

// One arena edge seen by the downward camera.
struct BoundaryDetection {
  double distance = 0;                 // signed perpendicular distance, m; negative = outside
  Eigen::Vector2d inward_normal{1, 0};  // unit, body frame
};

class BoundaryCamera {
 public:
  virtual ~BoundaryCamera() = default;
  virtual const std::vector<BoundaryDetection>& detections() const = 0;
};

}  // namespace swarmsweep::hal
