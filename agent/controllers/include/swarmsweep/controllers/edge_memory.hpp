// The arena edges a SoNS brain has met, as half-planes in its own odometry frame (sons-arw). The
// arena is convex, so every point inside lies inside every edge met; nothing is known beyond them.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace swarmsweep::controllers {

struct KnownEdge {
  Eigen::Vector2d normal{1, 0};  // inward, unit, odometry frame
  double offset = 0;             // signed distance of p: normal . p + offset (positive inside)
  bool stripped = false;         // the formation has swept the strip along it
  double distance(const Eigen::Vector2d& p) const { return normal.dot(p) + offset; }
};

class EdgeMemory {
 public:
  // Two sightings are one edge when their normals are within match_deg and their lines within match_m.
  EdgeMemory(double match_deg, double match_m);
  // An edge seen from `from` at signed distance `distance`, inward normal `normal` (odometry frame).
  // The newest sighting replaces the edge's line, so that odometry drift does not build up.
  // Returns the edge's index.
  std::size_t observe(const Eigen::Vector2d& from, double distance, const Eigen::Vector2d& normal);
  const std::vector<KnownEdge>& edges() const { return edges_; }
  KnownEdge& edge(std::size_t i) { return edges_[i]; }
  // The smallest signed distance of p to the edges met; +infinity before any.
  double clearance(const Eigen::Vector2d& p) const;

 private:
  double match_cos_, match_m_;
  std::vector<KnownEdge> edges_;
};

}  // namespace swarmsweep::controllers
