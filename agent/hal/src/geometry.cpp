#include "swarmsweep/hal/geometry.hpp"

#include <cmath>

namespace swarmsweep::hal {

double wrap_angle_slow(double rad) {
  double a = std::fmod(rad, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  if (a > M_PI) a -= 2.0 * M_PI;
  return a;
}

Rotation::Rotation(double rad) : c(std::cos(rad)), s(std::sin(rad)) {}

Eigen::Vector2d rotate(const Eigen::Vector2d& v, double rad) { return Rotation(rad)(v); }

Eigen::Vector2d heading_vector(double rad) { return {std::cos(rad), std::sin(rad)}; }

}  // namespace swarmsweep::hal
