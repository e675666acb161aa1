// Hardware in the loop: where a real vehicle is in the arena. Its autopilot reports a local frame
// (NED: x north, y east, z down; yaw clockwise from north) whose origin and orientation are its
// own. The vehicle's pose in that frame when it armed (`origin`) is taken to be its start pose in
// the arena (`start`, x, y, heading counter-clockwise from +x), which fixes the map between the two.
#pragma once

#include "swarmsweep/world/arena.hpp"

#include <Eigen/Core>

namespace swarmsweep::world {

struct ArenaPose {
  double x = 0, y = 0;
  double heading = 0;  // rad, counter-clockwise from +x
};

struct LocalPose {
  double north = 0, east = 0;
  double yaw = 0;  // rad, clockwise from north (MAVLink ATTITUDE.yaw)
};

class HilFrame {
 public:
  HilFrame(const ArenaPose& start, const LocalPose& origin);

  Eigen::Vector2d position(double north, double east) const;
  Eigen::Vector2d velocity(double v_north, double v_east) const;
  double heading(double yaw) const;  // in (-pi, pi]

 private:
  ArenaPose start_;
  LocalPose origin_;
  double turn_;  // from the local frame, mirrored to counter-clockwise, to the arena frame
};

// How far p lies outside the arena: its largest distance beyond an edge's line, 0 inside.
double distance_outside(const Arena& arena, const Eigen::Vector2d& p);

}  // namespace swarmsweep::world
