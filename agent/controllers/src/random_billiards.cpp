#include "swarmsweep/controllers/random_billiards.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::controllers {

using hal::deg2rad;
using hal::wrap_angle;

BilliardsCore::BilliardsCore(const RbParams& params) : p_(params) {}

void BilliardsCore::init(hal::Robot& robot, const char* needed_by) {
  robot_ = &robot;
  camera_ = &robot.require(robot.boundary_camera(), "boundary camera", needed_by);
  obstacles_ = &robot.require(robot.obstacle_sensor(), "obstacle sensor", needed_by);
  robot.flight().set_target_altitude(p_.altitude_m);
  robot.payload().set_active(true);
}

Reaction BilliardsCore::step() {
  if (continue_turn()) return Reaction::None;
  const Reaction r = react();
  if (r == Reaction::None) fly_straight();
  return r;
}

bool BilliardsCore::continue_turn() {
  robot_->flight().set_target_altitude(p_.altitude_m);
  robot_->payload().set_active(true);
  if (!turning_) return false;
  const double remaining = wrap_angle(target_yaw_ - robot_->flight().state().yaw);
  if (std::abs(remaining) > deg2rad(p_.heading_tolerance_deg)) {
    command_turn(remaining);
    return true;
  }
  turning_ = false;
  return false;
}

Reaction BilliardsCore::react() {
  if (auto heading = boundary_reaction()) {
    turn_by(*heading);
    return Reaction::Boundary;
  }
  if (auto turn = obstacle_reaction()) {
    turn_by(*turn);
    return Reaction::Obstacle;
  }
  return Reaction::None;
}

void BilliardsCore::turn_by(double rad) {
  turning_ = true;
  target_yaw_ = wrap_angle(robot_->flight().state().yaw + rad);
  command_turn(wrap_angle(rad));
}

std::optional<double> BilliardsCore::boundary_reaction() {
  const auto& detections = camera_->detections();
  std::vector<Eigen::Vector2d> near;
  bool heading_out = false;
  for (const auto& d : detections) {
    if (d.distance > p_.boundary_distance_m) continue;
    near.push_back(d.inward_normal);
    // Body x is the heading: a non-positive inward component means we fly out (or along) it.
    if (d.inward_normal.x() < 0) heading_out = true;
  }
  if (!heading_out) return std::nullopt;

  return sample_inward_heading(near, deg2rad(p_.reverse_exclusion_deg), robot_->random());
}

double sample_inward_heading(const std::vector<Eigen::Vector2d>& near, double exclusion, hal::Random& rng) {
  const auto allowed = [&](double a) {
    const Eigen::Vector2d u = hal::heading_vector(a);
    return std::all_of(near.begin(), near.end(), [&](const auto& n) { return u.dot(n) > 0; }) &&
           std::abs(wrap_angle(a - M_PI)) >= exclusion;
  };
  const double base = std::atan2(near.front().y(), near.front().x());
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double a = wrap_angle(base + rng.uniform(-M_PI / 2, M_PI / 2));
    if (allowed(a)) return a;
  }
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& n : near) sum += n;
  return std::atan2(sum.y(), sum.x());
}

std::optional<double> BilliardsCore::obstacle_reaction() {
  struct Band {
    double range, half_cone, turn_min, turn_max;
  };
  const Band bands[] = {
      {p_.short_range_m, deg2rad(p_.short_cone_deg / 2), p_.short_turn_min_deg, p_.short_turn_max_deg},
      {p_.medium_range_m, deg2rad(p_.medium_cone_deg / 2), p_.medium_turn_min_deg,
       p_.medium_turn_max_deg}};
  for (const auto& band : bands) {
    const Eigen::Vector3d* nearest = nullptr;
    double nearest_distance = band.range;
    for (const auto& o : obstacles_->obstacles()) {
      const double distance = std::hypot(o.x(), o.y());
      if (distance > nearest_distance) continue;
      if (std::abs(std::atan2(o.y(), o.x())) > band.half_cone) continue;
      nearest = &o;
      nearest_distance = distance;
    }
    if (!nearest) continue;
    const double magnitude = deg2rad(robot_->random().uniform(band.turn_min, band.turn_max));
    // Obstacle on the left (y >= 0) -> clockwise (negative yaw), on the right -> counter-clockwise.
    return nearest->y() >= 0 ? -magnitude : magnitude;
  }
  return std::nullopt;
}

void BilliardsCore::command_turn(double remaining) {
  const double max_rate = deg2rad(p_.turn_rate_deg_s);
  const double rate = std::clamp(remaining / robot_->clock().period_s(), -max_rate, max_rate);
  robot_->flight().set_body_velocity({0, 0}, rate);
}

void BilliardsCore::fly_straight() { robot_->flight().set_body_velocity({p_.speed_m_s, 0}, 0); }

}  // namespace swarmsweep::controllers
