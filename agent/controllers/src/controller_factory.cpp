#include "swarmsweep/controllers/controller_factory.hpp"

#include <algorithm>
#include <stdexcept>

namespace swarmsweep::controllers {

const std::vector<std::string>& available_approaches() {
  static const std::vector<std::string> names{"rb"};
  return names;
}

const std::vector<std::string>& paper_approaches() {
  static const std::vector<std::string> names{"sons-bs", "sons-rw", "rb", "ldr-random", "ldr-repulsive", "pm"};
  return names;
}

bool is_available(const std::string& approach) {
  const auto& names = available_approaches();
  return std::find(names.begin(), names.end(), approach) != names.end();
}

std::unique_ptr<Controller> make_controller(const std::string& approach, const ControllerParams& params) {
  if (approach == "rb") return std::make_unique<RandomBilliards>(params.rb);
  const auto& paper = paper_approaches();
  if (std::find(paper.begin(), paper.end(), approach) != paper.end()) {
    throw std::invalid_argument("approach '" + approach + "' is not implemented yet (available: rb)");
  }
  throw std::invalid_argument("unknown approach '" + approach +
                              "' (known: sons-bs, sons-rw, rb, ldr-random, ldr-repulsive, pm)");
}

}  // namespace swarmsweep::controllers
