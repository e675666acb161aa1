#include "swarmsweep/world/arena_start.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace swarmsweep::world {

namespace {

EdgeFrame frame_of(const Arena& arena, std::size_t i) {
  const auto& e = arena.edges()[i];
  EdgeFrame f;
  f.index = i;
  f.origin = e.a;
  f.length = (e.b - e.a).norm();
  f.along = (e.b - e.a) / f.length;
  f.in = e.inward_normal;
  return f;
}

std::string metres(double v) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << v;
  return text.str();
}

// The interval of t for which every node of the formation, with the brain at base + t * dir and
// heading yaw, is at least margin inside every edge (the first `nodes` nodes: those with an agent). Empty (lo > hi) when there is none.
struct Interval {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool feasible = true;
};

Interval inside_interval(const Arena& arena, const controllers::Formation& formation, int nodes,
                         const Eigen::Vector2d& base, const Eigen::Vector2d& dir, double yaw, double margin) {
  constexpr double kSlack = 1e-9;
  Interval r;
  for (int k = 0; k < std::min(nodes, formation.size()); ++k) {
    const Eigen::Vector2d node = base + hal::rotate(formation.offset_from(0, k), yaw);
    for (const auto& e : arena.edges()) {
      const double c = e.signed_distance(node) - margin, g = e.inward_normal.dot(dir);
      if (std::abs(g) < 1e-12) {
        if (c < -kSlack) r.feasible = false;
      } else if (g > 0) {
        r.lo = std::max(r.lo, -c / g);
      } else {
        r.hi = std::min(r.hi, -c / g);
      }
    }
  }
  if (r.lo > r.hi + kSlack) r.feasible = false;
  return r;
}

// Starts in a polygon given with round numbers come out round (the paper's brain at exactly
// (10, -19.5)), not a rounding error away.
double to_nanometres(double t) { return std::round(t * 1e9) / 1e9; }

}  // namespace

EdgeFrame edge_frame(const Arena& arena, const std::string& spec) {
  const auto& edges = arena.edges();
  if (spec == "longest") {
    std::size_t best = 0;
    for (std::size_t i = 1; i < edges.size(); ++i) {
      if ((edges[i].b - edges[i].a).norm() > (edges[best].b - edges[best].a).norm() + 1e-9) best = i;
    }
    return frame_of(arena, best);
  }
  const std::pair<const char*, Eigen::Vector2d> facing[] = {
      {"south", {0, -1}}, {"north", {0, 1}}, {"east", {1, 0}}, {"west", {-1, 0}}};
  for (const auto& [name, outward] : facing) {
    if (spec != name) continue;
    std::size_t best = 0;
    for (std::size_t i = 1; i < edges.size(); ++i) {
      if (-edges[i].inward_normal.dot(outward) > -edges[best].inward_normal.dot(outward) + 1e-9) best = i;
    }
    return frame_of(arena, best);
  }
  const auto index = static_cast<std::size_t>(std::stoul(spec));  // the config checked it
  if (index >= edges.size()) throw config::ConfigError("config: edge " + spec + ": the arena has " + std::to_string(edges.size()) + " edges");
  return frame_of(arena, index);
}

FormedPose formed_pose(const Arena& arena, const controllers::Formation& formation, const config::SonsStart& start,
                       const std::string& approach, bool shift_left, int agents, hal::Random& rng) {
  const EdgeFrame f = edge_frame(arena, start.edge);
  const std::string where = "along edge " + std::to_string(f.index) + " (" + metres(f.length) + " m)";
  if (approach == "sons-rw") {
    FormedPose pose;
    pose.brain = arena.edges()[f.index].b;  // the corner where the edge ends
    // The configured headings that point into the arena at that corner: from the next edge's
    // direction (the corner's turn, 90 degrees in a square) to back along this one (180).
    const auto& next = arena.edges()[(f.index + 1) % arena.edges().size()];
    const Eigen::Vector2d out = (next.b - next.a).normalized();
    const double turn_deg = hal::rad2deg(std::atan2(f.along.x() * out.y() - f.along.y() * out.x(), f.along.dot(out)));
    const double lo = std::max(start.rw_heading_min_deg, turn_deg), hi = std::min(start.rw_heading_max_deg, 180.0);
    if (lo > hi) {
      throw config::ConfigError("config: world.sons_start.rw_heading_min_deg: no heading from " + metres(start.rw_heading_min_deg) +
                                " to " + metres(start.rw_heading_max_deg) + " deg points into the arena at the corner after edge " +
                                std::to_string(f.index) + " (" + metres(turn_deg) + " to 180 deg do)");
    }
    const auto draw = [&] { return hal::wrap_angle(f.along_angle() + hal::deg2rad(rng.uniform(lo, hi))); };
    pose.yaw = draw();
    if (start.rw_brain == "corner") return pose;
    // In along the corner's bisector: away from both of its edges at once, whatever the heading. A
    // heading at which the line cannot come inside at all (a line longer than a narrow arena is
    // wide, turned across it) is drawn again.
    const Eigen::Vector2d bisector = (f.in + next.inward_normal).normalized();
    constexpr int kDraws = 1000;
    for (int i = 0; i < kDraws; ++i, pose.yaw = draw()) {
      const auto t = inside_interval(arena, formation, agents, pose.brain, bisector, pose.yaw, start.inset_m);
      if (!t.feasible || t.hi < std::max(0.0, t.lo)) continue;
      pose.brain += to_nanometres(std::max(0.0, t.lo)) * bisector;
      return pose;
    }
    throw config::ConfigError("config: world.sons_start.rw_brain: the SoNS-RW line (" + metres(2 * formation.max_radius()) +
                              " m) cannot be moved in from the corner at the end of edge " + std::to_string(f.index) +
                              " at any heading until every node is world.sons_start.inset_m = " + metres(start.inset_m) +
                              " m inside");
  }
  // SoNS-BS and sons-arw: the line along the edge, facing in, slid along it as far as it goes
  // towards the end it starts from.
  FormedPose pose;
  pose.yaw = std::atan2(f.in.y(), f.in.x());
  const Eigen::Vector2d base = f.origin + start.inset_m * f.in;
  const auto s = inside_interval(arena, formation, agents, base, f.along, pose.yaw, start.inset_m);
  if (!s.feasible) {
    throw config::ConfigError("config: world.sons_start.edge: the formed SoNS line (" + metres(2 * formation.max_radius()) +
                              " m) does not fit " + where + " with every node world.sons_start.inset_m = " +
                              metres(start.inset_m) + " m inside the arena");
  }
  // A line facing in has its right (-y) end towards `along`; SoNS-BS shifts left, so it starts at
  // the edge's far end.
  const bool far_end = approach != "sons-bs" || shift_left;
  pose.brain = f.origin + to_nanometres(far_end ? s.hi : s.lo) * f.along + start.inset_m * f.in;
  return pose;
}

}  // namespace swarmsweep::world
