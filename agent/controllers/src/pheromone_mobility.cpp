#include "swarmsweep/controllers/pheromone_mobility.hpp"

#include "swarmsweep/hal/geometry.hpp"

namespace swarmsweep::controllers {

ChoiceProbabilities choice_probabilities(const hal::PheromoneReading& r) {
  const double total = r.ahead + r.left + r.right;
  if (total <= 0) return {1, 0, 0};
  return {(total - r.ahead) / (2 * total), (total - r.right) / (2 * total), (total - r.left) / (2 * total)};
}

PheromoneMobility::PheromoneMobility(const RbParams& rb, const PmParams& pm, double paper_step_s)
    : core_(rb), p_(pm), paper_step_s_(paper_step_s) {}

void PheromoneMobility::init(hal::Robot& robot) {
  core_.init(robot, "PM");
  robot_ = &robot;
  pheromone_ = &robot.require(robot.pheromone_sensor(), "pheromone sensor (simulation only)", "PM");
}

std::int64_t PheromoneMobility::steps_of(double paper_steps) const {
  return control_steps(paper_steps, paper_step_s_, robot_->clock().period_s());
}

bool PheromoneMobility::response_active() const {
  return !core_.turning() && inhibition_.active(robot_->clock().step());
}

PheromoneChoice PheromoneMobility::choose(const hal::PheromoneReading& reading) {
  const auto p = choice_probabilities(reading);
  const double u = robot_->random().uniform01();
  if (u < p.forward) return PheromoneChoice::Forward;
  if (u < p.forward + p.right) return PheromoneChoice::Right;
  return PheromoneChoice::Left;
}

void PheromoneMobility::step() {
  const auto now = robot_->clock().step();
  if (core_.continue_turn()) return;
  inhibition_.settle(now);
  if (core_.react() != Reaction::None) {
    inhibition_.schedule(steps_of(p_.inhibit_after_rb_reaction_paper_steps));
    return;
  }
  const auto reading = pheromone_->read();
  if (reading.ahead <= 0 || !inhibition_.active(now)) {
    core_.fly_straight();
    return;
  }
  inhibition_.schedule(steps_of(p_.inhibit_after_pheromone_paper_steps));
  switch (choose(reading)) {
    case PheromoneChoice::Forward:
      inhibition_.settle(now + 1);  // no rotation: the window starts with the next step
      core_.fly_straight();
      break;
    case PheromoneChoice::Right:
      core_.turn_by(-hal::deg2rad(p_.turn_deg));
      break;
    case PheromoneChoice::Left:
      core_.turn_by(hal::deg2rad(p_.turn_deg));
      break;
  }
}

}  // namespace swarmsweep::controllers
