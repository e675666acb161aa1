#include "swarmsweep/controllers/formation.hpp"

#include <algorithm>
#include <stdexcept>

namespace swarmsweep::controllers {

Formation::Formation(std::vector<FormationNode> nodes) : nodes_(std::move(nodes)), children_(nodes_.size()) {
  if (nodes_.empty() || nodes_[0].parent != -1) throw std::invalid_argument("a formation's node 0 is its root");
  for (std::size_t i = 1; i < nodes_.size(); ++i) {
    const int p = nodes_[i].parent;
    if (p < 0 || p >= static_cast<int>(i)) throw std::invalid_argument("formation nodes must follow their parents");
    children_[static_cast<std::size_t>(p)].push_back(static_cast<int>(i));
  }
  subtrees_.reserve(nodes_.size());
  for (int n = 0; n < size(); ++n) subtrees_.push_back(breadth_first_below(n));
}

Formation Formation::caterpillar(const CaterpillarParams& p) {
  if (p.supervisors < 1 || p.supervisors % 2 == 0) {
    throw std::invalid_argument("a caterpillar needs an odd number of supervisors (the brain in the middle)");
  }
  const double group = p.sampling_per_supervisor * p.spacing_m;  // distance between supervisors
  std::vector<FormationNode> nodes{{-1, {0, 0}, p.supervisor_altitude_m, NodeRole::Brain}};
  std::vector<int> spine{0};
  // The spine grows from the brain to the left (+y), then to the right (-y).
  for (int side : {+1, -1}) {
    int parent = 0;
    for (int k = 0; k < p.supervisors / 2; ++k) {
      nodes.push_back({parent, {0, side * group}, p.supervisor_altitude_m, NodeRole::Supervisor});
      parent = static_cast<int>(nodes.size()) - 1;
      spine.push_back(parent);
    }
  }
  for (int s : spine) {
    for (int j = 0; j < p.sampling_per_supervisor; ++j) {
      const double y = (j - (p.sampling_per_supervisor - 1) / 2.0) * p.spacing_m;
      nodes.push_back({s, {0, y}, p.sampling_altitude_m, NodeRole::Sampling});
    }
  }
  Formation f(std::move(nodes));
  f.sampling_width_ = p.supervisors * p.sampling_per_supervisor * p.spacing_m;
  return f;
}

int Formation::depth(int n) const {
  int d = 0;
  while (node(n).parent >= 0) {
    n = node(n).parent;
    ++d;
  }
  return d;
}

bool Formation::is_ancestor(int ancestor, int n) const {
  while (node(n).parent >= 0) {
    n = node(n).parent;
    if (n == ancestor) return true;
  }
  return false;
}

std::vector<int> Formation::breadth_first_below(int n) const {
  std::vector<int> out;
  std::vector<int> frontier = children(n);
  while (!frontier.empty()) {
    std::vector<int> next;
    for (int c : frontier) {
      out.push_back(c);
      next.insert(next.end(), children(c).begin(), children(c).end());
    }
    frontier = std::move(next);
  }
  return out;
}

Eigen::Vector2d Formation::offset_from(int n, int m) const {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();  // frames are not rotated against each other
  while (m != n) {
    if (m < 0) throw std::invalid_argument("offset_from: not an ancestor");
    sum += node(m).offset;
    m = node(m).parent;
  }
  return sum;
}

double Formation::max_radius() const {
  double r = 0;
  for (int m = 0; m < size(); ++m) r = std::max(r, offset_from(0, m).norm());
  return r;
}

}  // namespace swarmsweep::controllers
