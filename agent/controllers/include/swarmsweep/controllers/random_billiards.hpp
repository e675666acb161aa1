// Random Billiards with randomised obstacle avoidance (the paper's RB), and the motion core that
// the other random walks (LDR, PM) build on.
#pragma once

#include "swarmsweep/controllers/controller.hpp"

#include <optional>

namespace swarmsweep::controllers {

struct RbParams {
  double speed_m_s = 1.0;       // target sampling velocity
  double altitude_m = 1.5;      // sampling altitude
  double turn_rate_deg_s = 90;  // yaw rate while turning on the spot
  double heading_tolerance_deg = 0.5;
  double boundary_distance_m = 0.05;
  double reverse_exclusion_deg = 5;
  double short_range_m = 1.0;
  double short_cone_deg = 90;  // full cone angle ahead
  double short_turn_min_deg = 10;
  double short_turn_max_deg = 30;
  double medium_range_m = 2.5;
  double medium_cone_deg = 60;
  double medium_turn_min_deg = 5;
  double medium_turn_max_deg = 70;
};

enum class Reaction { None, Boundary, Obstacle };

// A random heading (relative to the current one) pointing into the arena past every given inward
// normal, and at least `reverse_exclusion` rad away from the reverse heading: uniform over the
// allowed directions, by rejection from the first normal's half-plane.
double sample_inward_heading(const std::vector<Eigen::Vector2d>& inward_normals, double reverse_exclusion,
                             hal::Random& rng);

class BilliardsCore {
 public:
  explicit BilliardsCore(const RbParams& params);
  void init(hal::Robot& robot, const char* needed_by);

  // Finishes a turn in progress; otherwise reacts to a boundary, then to an obstacle; otherwise
  // flies straight at the sampling speed. Returns the reaction started in this step.
  // The methods built on RB call its three parts themselves, with their own rules in between.
  Reaction step();
  // Keeps turning towards the target heading; false once it is reached (or if not turning).
  bool continue_turn();
  // Starts a boundary or obstacle reaction if one is due.
  Reaction react();
  void fly_straight();
  // Starts a turn on the spot by `rad` relative to the current heading (ccw positive).
  void turn_by(double rad);
  bool turning() const { return turning_; }

  // The rules, exposed for tests and for the methods built on RB.
  // New heading relative to the current one after a boundary contact, or nothing.
  std::optional<double> boundary_reaction();
  // Relative turn away from an obstacle ahead, or nothing.
  std::optional<double> obstacle_reaction();

 private:
  void command_turn(double remaining);

  RbParams p_;
  hal::Robot* robot_ = nullptr;
  const hal::BoundaryCamera* camera_ = nullptr;
  const hal::ObstacleSensor* obstacles_ = nullptr;
  bool turning_ = false;
  double target_yaw_ = 0;
};

class RandomBilliards : public Controller {
 public:
  explicit RandomBilliards(const RbParams& params) : core_(params) {}
  void init(hal::Robot& robot) override { core_.init(robot, "RB"); }
  void step() override { core_.step(); }

 private:
  BilliardsCore core_;
};

}  // namespace swarmsweep::controllers
