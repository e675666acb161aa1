#include "swarmsweep/world/hil_frame.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <Eigen/Geometry>

#include <algorithm>

namespace swarmsweep::world {

// NED mirrored about north is a counter-clockwise frame with x north, y west: (n, -e), yaw -psi.
// Turning it by `turn_` = heading + psi0 puts the vehicle's heading at arming onto `start.heading`.
HilFrame::HilFrame(const ArenaPose& start, const LocalPose& origin)
    : start_(start), origin_(origin), turn_(start.heading + origin.yaw) {}

Eigen::Vector2d HilFrame::position(double north, double east) const {
  const Eigen::Vector2d moved = Eigen::Rotation2Dd(turn_) * Eigen::Vector2d(north - origin_.north, origin_.east - east);
  return Eigen::Vector2d(start_.x, start_.y) + moved;
}

Eigen::Vector2d HilFrame::velocity(double v_north, double v_east) const {
  return Eigen::Rotation2Dd(turn_) * Eigen::Vector2d(v_north, -v_east);
}

double HilFrame::heading(double yaw) const { return hal::wrap_angle(turn_ - yaw); }

double distance_outside(const Arena& arena, const Eigen::Vector2d& p) {
  double d = 0;
  for (const auto& e : arena.edges()) d = std::max(d, -e.signed_distance(p));
  return d;
}

}  // namespace swarmsweep::world
