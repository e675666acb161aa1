#pragma once

#include "swarmsweep/hal/robot.hpp"

#include <limits>

namespace swarmsweep::controllers {

// What a controller shows the people watching a run (the monitor); never an input to control.
struct Telemetry {
  int parent = -1;  // the SoNS parent's id; -1 for a brain, an unattached node or a random walker
  // SoNS: how far the node is from its place in the formation (relative to its parent), m, while
  // it keeps formation; NaN otherwise.
  double formation_error_m = std::numeric_limits<double>::quiet_NaN();
};

// A swarm controller, after ARGoS's CCI_Controller: it fetches its devices in init() (throwing
// hal::MissingDevice when the backend lacks one) and acts once per control step.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void init(hal::Robot& robot) = 0;
  virtual void step() = 0;
  virtual Telemetry telemetry() const { return {}; }
};

}  // namespace swarmsweep::controllers
