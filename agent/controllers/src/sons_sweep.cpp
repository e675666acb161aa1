#include "swarmsweep/controllers/sons_sweep.hpp"

#include "swarmsweep/controllers/random_billiards.hpp"
#include "swarmsweep/hal/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::controllers {

using hal::deg2rad;
using hal::wrap_angle;

namespace {
constexpr double kHeadingTolerance = 0.5 * M_PI / 180;

// The detection of an edge we are flying out of (inward normal against `direction`, body frame),
// if any, that we have crossed by more than `margin`: the deepest such.
const hal::BoundaryDetection* crossed_edge(hal::Robot& robot, const Eigen::Vector2d& direction, double margin) {
  const hal::BoundaryDetection* found = nullptr;
  for (const auto& e : robot.boundary_camera()->detections()) {
    if (e.inward_normal.dot(direction) >= 0 || e.distance >= -margin) continue;
    if (!found || e.distance < found->distance) found = &e;
  }
  return found;
}
}  // namespace

BoustrophedonSweep::BoustrophedonSweep(const SonsBsParams& p, double speed_m_s, double shift_m)
    : p_(p), speed_(speed_m_s), shift_m_(shift_m) {}

BrainMotion BoustrophedonSweep::step(hal::Robot& robot) {
  BrainMotion m;
  if (phase_ == Phase::Sweep) {
    const Eigen::Vector2d direction(direction_, 0);
    if (crossed_edge(robot, direction, p_.exit_margin_m)) {
      phase_ = Phase::Shift;
      shifted_m_ = 0;
    } else {
      m.velocity = speed_ * direction;
      return m;
    }
  }
  // Shift sideways by the formation's length, measured by the commanded speed and time.
  const double step_m = speed_ * robot.clock().period_s();
  if (shifted_m_ + step_m > shift_m_ + 1e-9) {
    direction_ = -direction_;
    phase_ = Phase::Sweep;
    m.velocity = speed_ * Eigen::Vector2d(direction_, 0);
    return m;
  }
  shifted_m_ += step_m;
  m.velocity = Eigen::Vector2d(0, p_.shift_left ? speed_ : -speed_);
  return m;
}

RandomWalkSweep::RandomWalkSweep(const SonsRwParams& p, double speed_m_s, double radius_m)
    : p_(p), speed_(speed_m_s), radius_(std::max(radius_m, 1e-3)) {}

RandomWalkSweep::Decision RandomWalkSweep::decide(const Eigen::Vector2d& n, hal::Random& rng) const {
  return decide(std::vector<Eigen::Vector2d>{n}, rng);
}

RandomWalkSweep::Decision RandomWalkSweep::decide(const std::vector<Eigen::Vector2d>& normals, hal::Random& rng) const {
  Decision d;
  const Eigen::Vector2d& n = normals.front();
  d.theta_rand = sample_inward_heading(normals, deg2rad(p_.reverse_exclusion_deg), rng);
  d.d_rand = d.theta_rand >= 0 ? +1 : -1;
  // The line (perpendicular to travel) lies along the boundary when we head along its normal.
  const double a1 = std::atan2(n.y(), n.x());
  const double a2 = wrap_angle(a1 + M_PI);
  d.align = std::abs(a1) <= std::abs(a2) ? a1 : a2;
  d.d_adjust = std::abs(d.align) < kHeadingTolerance ? 0 : (d.align > 0 ? +1 : -1);
  return d;
}

BrainMotion RandomWalkSweep::rotate_towards(hal::Robot& robot, double target_yaw, double rate, bool paused) {
  BrainMotion m;
  m.sampling_paused = paused;
  const double remaining = wrap_angle(target_yaw - robot.flight().state().yaw);
  m.yaw_rate = std::clamp(remaining / robot.clock().period_s(), -rate, rate);
  return m;
}

BrainMotion RandomWalkSweep::step(hal::Robot& robot) {
  const double yaw = robot.flight().state().yaw;
  const auto reached = [&](double target) { return std::abs(wrap_angle(target - yaw)) < kHeadingTolerance; };
  if (phase_ == Phase::Straight) {
    if (const auto* edge = crossed_edge(robot, {1, 0}, p_.overshoot_m)) {
      std::vector<Eigen::Vector2d> normals{edge->inward_normal};
      for (const auto& e : robot.boundary_camera()->detections()) {
        if (&e != edge && e.distance < 0) normals.push_back(e.inward_normal);  // a corner: stay clear of both
      }
      const Decision d = decide(normals, robot.random());
      target_yaw_ = wrap_angle(yaw + d.theta_rand);
      align_yaw_ = wrap_angle(yaw + d.align);
      phase_ = d.d_rand == d.d_adjust ? Phase::Align : Phase::Pause;
      pause_steps_ = 0;
      robot.log().debug("SoNS-RW: boundary, theta_rand {:.1f} deg, D_rand {}, D_adjust {}", hal::rad2deg(d.theta_rand),
                        d.d_rand, d.d_adjust);
    } else {
      BrainMotion m;
      m.velocity = {speed_, 0};
      return m;
    }
  }
  if (phase_ == Phase::Align) {
    if (!reached(align_yaw_)) return rotate_towards(robot, align_yaw_, align_rate(), false);
    phase_ = Phase::Pause;
  }
  if (phase_ == Phase::Pause) {
    if (pause_steps_++ < p_.pause_lead_steps) {
      BrainMotion hold;
      hold.sampling_paused = true;
      return hold;
    }
    phase_ = Phase::Prepare;
  }
  if (!reached(target_yaw_)) return rotate_towards(robot, target_yaw_, prepare_rate(), true);
  phase_ = Phase::Straight;
  BrainMotion m;
  m.velocity = {speed_, 0};
  return m;
}

SonsController::SonsController(const SonsParams& node, std::unique_ptr<SweepBehaviour> brain_behaviour)
    : formation_(Formation::caterpillar(node.formation)), node_(node, formation_), behaviour_(std::move(brain_behaviour)) {}

void SonsController::init(hal::Robot& robot) {
  robot_ = &robot;
  robot.require(robot.boundary_camera(), "boundary camera", "SoNS");
  node_.init(robot);
}

void SonsController::step() {
  node_.update_hierarchy();
  BrainMotion motion;
  if (node_.is_brain() && node_.go()) {
    behaviour_->hear(node_.member_edges());
    motion = behaviour_->step(*robot_);
  }
  node_.act(motion);
}

}  // namespace swarmsweep::controllers
