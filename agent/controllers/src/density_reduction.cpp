#include "swarmsweep/controllers/density_reduction.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::controllers {

LdrParams LdrParams::random_defaults() { return LdrParams{}; }

LdrParams LdrParams::repulsive_defaults() {
  LdrParams p;
  p.reaction = DensityReaction::Repulsive;
  p.beacon_range_m = 5;
  p.density_threshold = 3;
  p.notify_range_m = 5;
  p.inhibit_after_notification_paper_steps = 350;  // after the repulsive rotation
  p.inhibit_after_obstacle_paper_steps = 350;
  p.inhibit_after_boundary_paper_steps = 0;  // the paper names rotations and obstacles only
  return p;
}

DensityReduction::DensityReduction(const RbParams& rb, const LdrParams& ldr, double paper_step_s)
    : core_(rb), p_(ldr), paper_step_s_(paper_step_s) {}

void DensityReduction::init(hal::Robot& robot) {
  const char* name = p_.reaction == DensityReaction::Random ? "LDR-Random" : "LDR-Repulsive";
  core_.init(robot, name);
  robot_ = &robot;
  radio_ = &robot.require(robot.radio(), "radio", name);
  if (p_.reaction == DensityReaction::Repulsive && !radio_->reports_sender_position()) {
    throw hal::MissingDevice("backend '" + robot.backend() +
                             "' has a radio that cannot tell a sender's relative position, which LDR-Repulsive needs");
  }
}

std::int64_t DensityReduction::steps_of(double paper_steps) const {
  return control_steps(paper_steps, paper_step_s_, robot_->clock().period_s());
}

bool DensityReduction::density_reduction_active() const {
  return !core_.turning() && inhibition_.active(robot_->clock().step());
}

DensityReduction::Heard DensityReduction::listen(const std::vector<hal::RadioMessage>& inbox) {
  Heard heard;
  listen(inbox, heard);
  return heard;
}

void DensityReduction::listen(const std::vector<hal::RadioMessage>& inbox, Heard& heard) {
  heard.beacon_ids.clear();
  heard.beacon_positions.clear();
  heard.notified = false;
  thread_local std::vector<const hal::RadioMessage*> beacons;
  beacons.clear();
  for (const auto& m : inbox) {
    if (m.payload.size() != 1) continue;
    const auto kind = static_cast<LdrMessage>(m.payload[0]);
    if (kind == LdrMessage::HighDensity) heard.notified = true;
    if (kind == LdrMessage::Beacon) beacons.push_back(&m);
  }
  // By ascending id, each id's first beacon. A simulated inbox comes ordered by sender already.
  const auto by_sender = [](const hal::RadioMessage* a, const hal::RadioMessage* b) { return a->sender < b->sender; };
  if (!std::is_sorted(beacons.begin(), beacons.end(), by_sender)) std::stable_sort(beacons.begin(), beacons.end(), by_sender);
  for (std::size_t i = 0; i < beacons.size(); ++i) {
    if (i > 0 && beacons[i]->sender == beacons[i - 1]->sender) continue;
    heard.beacon_ids.push_back(beacons[i]->sender);
    if (beacons[i]->sender_position) heard.beacon_positions.push_back(*beacons[i]->sender_position);
  }
}

std::optional<double> DensityReduction::density_turn(const Heard& heard) {
  if (p_.reaction == DensityReaction::Random) {
    return -hal::deg2rad(robot_->random().uniform(p_.turn_min_deg, p_.turn_max_deg));  // clockwise
  }
  if (heard.beacon_positions.empty()) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : heard.beacon_positions) mean += p.head<2>();
  mean /= static_cast<double>(heard.beacon_positions.size());
  if (mean.norm() < 1e-6) return std::nullopt;
  return hal::wrap_angle(std::atan2(-mean.y(), -mean.x()));  // wrapped: the shortest rotation
}

void DensityReduction::step() {
  const auto now = robot_->clock().step();
  listen(radio_->received(), heard_);
  const Heard& heard = heard_;
  const bool turning = core_.continue_turn();
  if (!turning) inhibition_.settle(now);
  const bool active = !turning && inhibition_.active(now);
  // The two payloads built once: a braced payload here allocated twice per UAV and step.
  static const hal::Payload beacon{static_cast<std::uint8_t>(LdrMessage::Beacon)};
  static const hal::Payload high_density{static_cast<std::uint8_t>(LdrMessage::HighDensity)};
  radio_->broadcast(beacon, p_.beacon_range_m);
  if (active && static_cast<int>(heard.beacon_ids.size()) >= p_.density_threshold) {
    radio_->broadcast(high_density, p_.notify_range_m);
  }
  if (turning) return;

  switch (core_.react()) {
    case Reaction::Boundary:
      inhibition_.schedule(steps_of(p_.inhibit_after_boundary_paper_steps));
      return;
    case Reaction::Obstacle:
      inhibition_.schedule(steps_of(p_.inhibit_after_obstacle_paper_steps));
      return;
    case Reaction::None:
      break;
  }
  if (active && heard.notified) {
    if (const auto turn = density_turn(heard)) {
      core_.turn_by(*turn);
      inhibition_.schedule(steps_of(p_.inhibit_after_notification_paper_steps));
      return;
    }
  }
  core_.fly_straight();
}

}  // namespace swarmsweep::controllers
