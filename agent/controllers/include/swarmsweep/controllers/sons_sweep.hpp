// The SoNS methods: every node runs SonsNode; the brain also runs a sweep behaviour that moves the
// whole formation: the boustrophedon sweep (SoNS-BS) or the random walk (SoNS-RW).
#pragma once

#include "swarmsweep/controllers/controller.hpp"
#include "swarmsweep/controllers/sons_node.hpp"

#include <memory>

namespace swarmsweep::controllers {

struct SonsBsParams {
  double exit_margin_m = 0.5;  // leave the boundary by this much before shifting
  bool shift_left = true;      // shift towards the brain's left (+y) after each sweep
};

struct SonsRwParams {
  double overshoot_m = 0.95;          // cross the boundary by more than this before turning
  double reverse_exclusion_deg = 30;  // theta_rand never this close to the reciprocal heading
  double preparation_speed_m_s = 3.0;  // tip speed of the farthest node while sampling is paused
  int pause_lead_steps = 4;  // hold still with sampling paused this long before rotating, so that
                             // the pause reaches every level of the tree first
};

// The brain's behaviour: one motion per step for the whole formation.
class SweepBehaviour {
 public:
  virtual ~SweepBehaviour() = default;
  // Before each step: the edges the brain's members reported (SonsParams::report_edges), in its body frame.
  virtual void hear(const std::vector<hal::BoundaryDetection>& /*member_edges*/) {}
  virtual BrainMotion step(hal::Robot& robot) = 0;
};


class BoustrophedonSweep : public SweepBehaviour {
 public:
  enum class Phase { Sweep, Shift };
  BoustrophedonSweep(const SonsBsParams& p, double speed_m_s, double shift_m);
  BrainMotion step(hal::Robot& robot) override;
  Phase phase() const { return phase_; }
  int direction() const { return direction_; }

 private:
  SonsBsParams p_;
  double speed_, shift_m_;
  Phase phase_ = Phase::Sweep;
  int direction_ = +1;  // +1 forward, -1 backward along the body x axis
  double shifted_m_ = 0;
};

class RandomWalkSweep : public SweepBehaviour {
 public:
  enum class Phase { Straight, Align, Pause, Prepare };
  // radius_m: distance of the farthest sampling node from the brain (sets the rotation speeds).
  RandomWalkSweep(const SonsRwParams& p, double speed_m_s, double radius_m);
  BrainMotion step(hal::Robot& robot) override;
  Phase phase() const { return phase_; }

  // The decision at a boundary, exposed for tests: given the boundary's inward normal (body
  // frame), the new relative heading theta_rand, the rotation directions D_rand and D_adjust
  // (+1 ccw, -1 cw) and the alignment rotation (relative, rad).
  struct Decision {
    double theta_rand = 0;
    int d_rand = 0, d_adjust = 0;
    double align = 0;
  };
  Decision decide(const Eigen::Vector2d& inward_normal, hal::Random& rng) const;
  // At a corner: theta_rand inward past every edge crossed; alignment with the deepest one.
  Decision decide(const std::vector<Eigen::Vector2d>& crossed_normals, hal::Random& rng) const;
  double align_rate() const { return speed_ / radius_; }
  double prepare_rate() const { return p_.preparation_speed_m_s / radius_; }

 private:
  BrainMotion rotate_towards(hal::Robot& robot, double target_yaw, double rate, bool paused);

  SonsRwParams p_;
  double speed_, radius_;
  Phase phase_ = Phase::Straight;
  double align_yaw_ = 0, target_yaw_ = 0;
  int pause_steps_ = 0;
};

class SonsController : public Controller {
 public:
  SonsController(const SonsParams& node, std::unique_ptr<SweepBehaviour> brain_behaviour);
  void init(hal::Robot& robot) override;
  void step() override;
  const SonsNode& node() const { return node_; }
  Telemetry telemetry() const override { return {node_.parent(), node_.formation_error_m()}; }

 private:
  Formation formation_;
  SonsNode node_;
  std::unique_ptr<SweepBehaviour> behaviour_;
  hal::Robot* robot_ = nullptr;
};

}  // namespace swarmsweep::controllers
