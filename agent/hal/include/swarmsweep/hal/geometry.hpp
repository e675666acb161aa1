#pragma once

#include <Eigen/Core>

namespace swarmsweep::hal {

double deg2rad(double deg);
double rad2deg(double rad);
// Wraps an angle to (-pi, pi].
double wrap_angle(double rad);
// A counter-clockwise rotation by `rad`, its cosine and sine computed once for many vectors.
struct Rotation {
  explicit Rotation(double rad);
  Eigen::Vector2d operator()(const Eigen::Vector2d& v) const { return {c * v.x() - s * v.y(), s * v.x() + c * v.y()}; }
  double c, s;
};
// Rotates a 2-D vector counter-clockwise by `rad`: Rotation(rad)(v).
Eigen::Vector2d rotate(const Eigen::Vector2d& v, double rad);
Eigen::Vector2d heading_vector(double rad);

}  // namespace swarmsweep::hal
