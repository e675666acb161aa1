// Small builders shared by the world model tests.
#pragma once

#include "swarmsweep/hal/geometry.hpp"
#include "swarmsweep/protocol/step_data.hpp"
#include "swarmsweep/world/uav_model.hpp"
#include "swarmsweep/world/world.hpp"

namespace swarmsweep::world::test {

inline UavState uav_at(double x, double y, double z, double yaw_deg = 0, bool alive = true) {
  UavState s;
  s.position = {x, y, z};
  s.yaw = hal::deg2rad(yaw_deg);
  s.alive = alive;
  return s;
}

inline protocol::Command command(double body_vx, double altitude, bool sampling, double yaw_rate = 0) {
  protocol::Command c;
  c.body_vx = body_vx;
  c.altitude = altitude;
  c.sampling = sampling;
  c.yaw_rate = yaw_rate;
  return c;
}

// Gives every UAV of `w` the same command for `steps` control steps.
inline void run(World& w, const protocol::Command& c, int steps) {
  const std::vector<const protocol::Command*> all(w.size(), &c);
  for (int k = 0; k < steps; ++k) w.advance(all);
}

}  // namespace swarmsweep::world::test
