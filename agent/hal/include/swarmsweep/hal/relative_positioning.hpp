#pragma once

#include <Eigen/Core>
#include <vector>

namespace swarmsweep::hal {

struct NeighbourPose {
  int id = 0;
  Eigen::Vector3d position{0, 0, 0};  // body frame, m
  double yaw = 0;                      // the neighbour's heading relative to ours, rad
};

// Vision-based relative positioning of nearby UAVs (SoNS).
class RelativePositioning {
 public:
  virtual ~RelativePositioning() = default;
  virtual const std::vector<NeighbourPose>& neighbours() const = 0;
};

}  // namespace swarmsweep::hal
