#pragma once

#include <Eigen/Core>

namespace swarmsweep::hal {

struct FlightState {
  double altitude = 0;               // m above ground
  Eigen::Vector3d body_velocity{0, 0, 0};  // m/s, body frame (x forward, y left, z up)
  double yaw = 0;                    // heading estimate, rad; its zero is arbitrary
  double yaw_rate = 0;               // rad/s, counter-clockwise positive
};

// Setpoints hold until changed; the backend sends them to the vehicle every control step.
class FlightController {
 public:
  virtual ~FlightController() = default;
  virtual void set_body_velocity(const Eigen::Vector2d& velocity, double yaw_rate) = 0;
  virtual void set_target_altitude(double altitude) = 0;
  virtual FlightState state() const = 0;
};

}  // namespace swarmsweep::hal
