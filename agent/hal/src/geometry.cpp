#include "swarmsweep/hal/geometry.hpp"

#include <cmath>

namespace swarmsweep::hal {

double deg2rad(double deg) { return deg * M_PI / 180.0; }
double rad2deg(double rad) { return rad * 180.0 / M_PI; }

double wrap_angle(double rad) {
  // Already in range: what the fmod below would return (fmod is exact), without its cost.
  if (rad > -M_PI && rad <= M_PI) return rad;
  double a = std::fmod(rad, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  if (a > M_PI) a -= 2.0 * M_PI;
  return a;
}

Rotation::Rotation(double rad) : c(std::cos(rad)), s(std::sin(rad)) {}

Eigen::Vector2d rotate(const Eigen::Vector2d& v, double rad) { return Rotation(rad)(v); }

Eigen::Vector2d heading_vector(double rad) { return {std::cos(rad), std::sin(rad)}; }

}  // namespace swarmsweep::hal
