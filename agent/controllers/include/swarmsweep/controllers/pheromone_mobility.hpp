// The pheromone-based mobility model on top of Random Billiards (the paper's PM, after Kuiper &
// Nadjm-Tehrani): with pheromone ahead, go on, turn right or turn left with probabilities that
// favour the least-marked direction.
#pragma once

#include "swarmsweep/controllers/inhibition.hpp"
#include "swarmsweep/controllers/random_billiards.hpp"

namespace swarmsweep::controllers {

struct PmParams {
  double turn_deg = 45;
  double inhibit_after_pheromone_paper_steps = 25;
  double inhibit_after_rb_reaction_paper_steps = 50;  // after a boundary or obstacle reaction
};

enum class PheromoneChoice { Forward, Right, Left };

struct ChoiceProbabilities {
  double forward, right, left;  // sum to 1
};
// p_A = (total - ahead) / (2 total), p_R = (total - right) / (2 total), p_L = (total - left) / (2 total).
ChoiceProbabilities choice_probabilities(const hal::PheromoneReading& reading);

class PheromoneMobility : public Controller {
 public:
  PheromoneMobility(const RbParams& rb, const PmParams& pm, double paper_step_s);
  void init(hal::Robot& robot) override;
  void step() override;

  // Draws a choice for a reading with pheromone ahead (for tests).
  PheromoneChoice choose(const hal::PheromoneReading& reading);
  bool response_active() const;

 private:
  std::int64_t steps_of(double paper_steps) const;

  BilliardsCore core_;
  PmParams p_;
  double paper_step_s_;
  hal::Robot* robot_ = nullptr;
  const hal::PheromoneSensor* pheromone_ = nullptr;
  Inhibition inhibition_;
};

}  // namespace swarmsweep::controllers
