#pragma once

#include <Eigen/Core>

namespace swarmsweep::hal {

double deg2rad(double deg);
double rad2deg(double rad);
// Wraps an angle to (-pi, pi].
double wrap_angle(double rad);
// Rotates a 2-D vector counter-clockwise by `rad`.
Eigen::Vector2d rotate(const Eigen::Vector2d& v, double rad);
Eigen::Vector2d heading_vector(double rad);

}  // namespace swarmsweep::hal
