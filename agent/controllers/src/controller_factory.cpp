#include "swarmsweep/controllers/controller_factory.hpp"

#include <algorithm>
#include <stdexcept>

namespace swarmsweep::controllers {

const std::vector<std::string>& available_approaches() {
  static const std::vector<std::string> names{"sons-bs", "sons-rw", "rb", "ldr-random", "ldr-repulsive", "pm", "sons-arw"};
  return names;
}

bool is_sons(const std::string& approach) {
  return approach == "sons-bs" || approach == "sons-rw" || approach == "sons-arw";
}

const std::vector<std::string>& paper_approaches() {
  static const std::vector<std::string> names{"sons-bs", "sons-rw", "rb", "ldr-random", "ldr-repulsive", "pm"};
  return names;
}

bool is_available(const std::string& approach) {
  const auto& names = available_approaches();
  return std::find(names.begin(), names.end(), approach) != names.end();
}

namespace {
std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}
}  // namespace

void require_available(const std::string& approach) {
  if (is_available(approach)) return;
  const auto& paper = paper_approaches();
  if (std::find(paper.begin(), paper.end(), approach) != paper.end()) {
    throw std::invalid_argument("approach '" + approach + "' is not implemented yet (available: " +
                                joined(available_approaches()) + ")");
  }
  throw std::invalid_argument("unknown approach '" + approach + "' (known: " + joined(paper) + ")");
}

std::unique_ptr<Controller> make_controller(const std::string& approach, const ControllerParams& params) {
  if (approach == "rb") return std::make_unique<RandomBilliards>(params.rb);
  if (approach == "ldr-random") return std::make_unique<DensityReduction>(params.rb, params.ldr_random, params.paper_step_s);
  if (approach == "ldr-repulsive") {
    return std::make_unique<DensityReduction>(params.rb, params.ldr_repulsive, params.paper_step_s);
  }
  if (approach == "pm") return std::make_unique<PheromoneMobility>(params.rb, params.pm, params.paper_step_s);
  if (is_sons(approach)) {
    const auto formation = Formation::caterpillar(params.sons.formation);
    SonsParams node = params.sons;
    std::unique_ptr<SweepBehaviour> brain;
    if (approach == "sons-bs") {
      brain = std::make_unique<BoustrophedonSweep>(params.sons_bs, params.sons.speed_m_s, formation.sampling_width());
    } else if (approach == "sons-rw") {
      brain = std::make_unique<RandomWalkSweep>(params.sons_rw, params.sons.speed_m_s, formation.max_radius());
    } else {
      node.report_edges = params.sons_arw.keep_inside;
      node.sample_while_paused_if_slow = params.sons_arw.sample_near_pivot;
      brain = std::make_unique<AdaptiveWalkSweep>(params.sons_arw, params.sons.speed_m_s, formation);
    }
    return std::make_unique<SonsController>(node, std::move(brain));
  }
  require_available(approach);
  throw std::logic_error("approach '" + approach + "' is available but has no constructor");
}

}  // namespace swarmsweep::controllers
