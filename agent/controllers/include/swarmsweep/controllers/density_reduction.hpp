// Local density reduction on top of Random Billiards (the paper's LDR-Random and LDR-Repulsive):
// every UAV beacons its id each step; one that hears at least `density_threshold` distinct ids in a
// step notifies its neighbours; a notified UAV turns away, then density reduction rests a while.
#pragma once

#include "swarmsweep/controllers/inhibition.hpp"
#include "swarmsweep/controllers/random_billiards.hpp"

#include <optional>
#include <vector>

namespace swarmsweep::controllers {

enum class DensityReaction {
  Random,    // turn a random 70-90 deg clockwise
  Repulsive  // turn the shortest way to face away from the detected neighbours' mean position
};

struct LdrParams {
  DensityReaction reaction = DensityReaction::Random;
  double beacon_range_m = 10;
  int density_threshold = 5;  // distinct ids in one step
  double notify_range_m = 10;
  double turn_min_deg = 70;  // Random only
  double turn_max_deg = 90;
  double inhibit_after_notification_paper_steps = 50;
  double inhibit_after_obstacle_paper_steps = 350;
  double inhibit_after_boundary_paper_steps = 350;

  static LdrParams random_defaults();
  static LdrParams repulsive_defaults();
};

// Radio payloads of the LDR methods: one byte, the message kind (the sender id comes with it).
enum class LdrMessage : std::uint8_t { Beacon = 1, HighDensity = 2 };

class DensityReduction : public Controller {
 public:
  DensityReduction(const RbParams& rb, const LdrParams& ldr, double paper_step_s);
  void init(hal::Robot& robot) override;
  void step() override;

  // The rules, exposed for tests.
  struct Heard {
    std::vector<int> beacon_ids;                  // distinct, ascending
    std::vector<Eigen::Vector3d> beacon_positions;  // one per distinct id, when the radio tells
    bool notified = false;
  };
  static Heard listen(const std::vector<hal::RadioMessage>& inbox);
  static void listen(const std::vector<hal::RadioMessage>& inbox, Heard& into);  // into's storage reused
  // Relative turn for a notified UAV, or nothing (e.g. no neighbour positions to repel from).
  std::optional<double> density_turn(const Heard& heard);
  bool density_reduction_active() const;

 private:
  std::int64_t steps_of(double paper_steps) const;

  BilliardsCore core_;
  LdrParams p_;
  double paper_step_s_;
  hal::Robot* robot_ = nullptr;
  hal::Radio* radio_ = nullptr;
  Inhibition inhibition_;
  Heard heard_;  // this step's, kept for its storage
};

}  // namespace swarmsweep::controllers
