#pragma once

#include "swarmsweep/controllers/adaptive_walk.hpp"
#include "swarmsweep/controllers/controller.hpp"
#include "swarmsweep/controllers/density_reduction.hpp"
#include "swarmsweep/controllers/pheromone_mobility.hpp"
#include "swarmsweep/controllers/random_billiards.hpp"
#include "swarmsweep/controllers/sons_sweep.hpp"

#include <memory>
#include <string>
#include <vector>

namespace swarmsweep::controllers {

struct ControllerParams {
  double paper_step_s = 0.026;  // length of one of the paper's ARGoS steps (SPEC section 7)
  RbParams rb;
  LdrParams ldr_random = LdrParams::random_defaults();
  LdrParams ldr_repulsive = LdrParams::repulsive_defaults();
  PmParams pm;
  SonsParams sons;
  SonsBsParams sons_bs;
  SonsRwParams sons_rw;
  SonsArwParams sons_arw;
};

// The approaches this build can run, by their command-line names.
const std::vector<std::string>& available_approaches();
// The paper's approaches, including any this build does not have yet.
const std::vector<std::string>& paper_approaches();
bool is_available(const std::string& approach);
// The approaches flown as one SoNS: sons-bs, sons-rw and sons-arw.
bool is_sons(const std::string& approach);
// Throws std::invalid_argument with a one-line reason unless the approach is available.
void require_available(const std::string& approach);

// Throws std::invalid_argument naming the approach when it is unknown or not built.
std::unique_ptr<Controller> make_controller(const std::string& approach, const ControllerParams& params);

}  // namespace swarmsweep::controllers
