#pragma once

#if defined(__FMA__) || defined(__FMA4__) || defined(__AVX512F__)
#error "swarmsweep: fused multiply-add is on (-march?); Eigen would use it and results would change (see CMakeLists.txt)"
#endif

#include <Eigen/Core>

#include <cmath>

namespace swarmsweep::hal {

// Inline: the world calls these for every UAV every sub-step.
inline double deg2rad(double deg) { return deg * M_PI / 180.0; }
inline double rad2deg(double rad) { return rad * 180.0 / M_PI; }
double wrap_angle_slow(double rad);  // wrap_angle for an angle out of range
// Wraps an angle to (-pi, pi]. Already in range: what fmod would return (fmod is exact), without its cost.
inline double wrap_angle(double rad) { return rad > -M_PI && rad <= M_PI ? rad : wrap_angle_slow(rad); }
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
