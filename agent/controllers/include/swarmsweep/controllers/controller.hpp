#pragma once

#include "swarmsweep/hal/robot.hpp"

namespace swarmsweep::controllers {

// A swarm controller, after ARGoS's CCI_Controller: it fetches its devices in init() (throwing
// hal::MissingDevice when the backend lacks one) and acts once per control step.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void init(hal::Robot& robot) = 0;
  virtual void step() = 0;
};

}  // namespace swarmsweep::controllers
