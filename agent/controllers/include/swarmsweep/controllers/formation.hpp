// A SoNS target formation as data: a tree of nodes, each with its pose relative to its parent
// (x forward = direction of travel, y left) and its absolute altitude.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace swarmsweep::controllers {

enum class NodeRole { Brain, Supervisor, Sampling };

struct FormationNode {
  int parent = -1;                   // -1 for the root (the brain's node)
  Eigen::Vector2d offset{0, 0};      // position in the parent's frame, m
  double altitude = 0;               // m
  NodeRole role = NodeRole::Sampling;
};

struct CaterpillarParams {
  int supervisors = 5;           // including the brain, along the spine S1-S2-brain-S3-S4
  int sampling_per_supervisor = 4;
  double spacing_m = 1.0;        // between neighbouring sampling UAVs
  double supervisor_altitude_m = 4.0;
  double sampling_altitude_m = 1.5;
};

class Formation {
 public:
  explicit Formation(std::vector<FormationNode> nodes);
  // The paper's caterpillar tree in line formation (node 0 = brain).
  static Formation caterpillar(const CaterpillarParams& p);

  int size() const { return static_cast<int>(nodes_.size()); }
  const FormationNode& node(int n) const { return nodes_[static_cast<std::size_t>(n)]; }
  const std::vector<int>& children(int n) const { return children_[static_cast<std::size_t>(n)]; }
  int depth(int n) const;
  bool is_ancestor(int ancestor, int n) const;  // strict
  // Every node below n, shallowest first.
  const std::vector<int>& subtree(int n) const { return subtrees_[static_cast<std::size_t>(n)]; }
  // Position of descendant m in the frame of its ancestor n (n == m gives zero).
  Eigen::Vector2d offset_from(int n, int m) const;
  // Half the extent of the formation across the direction of travel (the farthest node from the root).
  double max_radius() const;
  // Width swept by the sampling nodes: their count times the spacing (the "formation length").
  double sampling_width() const { return sampling_width_; }

 private:
  std::vector<int> breadth_first_below(int n) const;

  std::vector<FormationNode> nodes_;
  std::vector<std::vector<int>> children_;
  std::vector<std::vector<int>> subtrees_;
  double sampling_width_ = 0;
};

}  // namespace swarmsweep::controllers
