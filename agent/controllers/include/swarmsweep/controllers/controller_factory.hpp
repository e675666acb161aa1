#pragma once

#include "swarmsweep/controllers/controller.hpp"
#include "swarmsweep/controllers/random_billiards.hpp"

#include <memory>
#include <string>
#include <vector>

namespace swarmsweep::controllers {

struct ControllerParams {
  RbParams rb;
};

// The approaches this build can run, by their command-line names.
const std::vector<std::string>& available_approaches();
// The paper's approaches, including any this build does not have yet.
const std::vector<std::string>& paper_approaches();
bool is_available(const std::string& approach);

// Throws std::invalid_argument naming the approach when it is unknown or not built.
std::unique_ptr<Controller> make_controller(const std::string& approach, const ControllerParams& params);

}  // namespace swarmsweep::controllers
