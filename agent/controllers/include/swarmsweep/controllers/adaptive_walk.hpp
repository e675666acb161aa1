// sons-arw, beyond the paper: the adaptive SoNS random walk that the paper leaves for future work.
// The brain steers the whole line with what the HAL gives it and its members report: their
// cameras' edges, its own odometry and yaw. Four rules, each with a switch for the ablation:
//  - keep_inside: a leg ends before any node comes within inside_margin_m of an edge met, and a
//    turn keeps every node inside (the paper's SoNS-RW turns with half its line outside); without
//    it, a leg ends and the line turns as SoNS-RW's: the brain overshoot_m out, about the brain;
//  - pivot_turns: a turn may rotate the line about either end, so that the end at the edge stays
//    put and the line swings inwards (about the brain, half the line would swing out);
//  - edge_strips: at an edge not swept along yet, the next leg runs along it with one end of the
//    line at the edge, so that edges and corners never wait for a leg to end there;
//  - fresh_heading: of heading_candidates random headings, the leg that sweeps the most ground
//    not swept for memory_horizon_s, per second of turn and leg, wins;
//  - shift_back: among the candidates, SoNS-BS's move: shift along the edge met by the line's
//    length, then sweep back beside the swath just swept;
//  - crab_legs: a leg may also fly with the line parallel to an edge met rather than across its
//    travel (up to crab_max_deg off), so that a line sliding along one edge into a corner lies
//    along the other edge when it gets there: the corner is swept to its tip;
//  - fresh_targets: candidates aimed at the ground never swept: the line shifts straight and turns
//    about the brain, or turns and then shifts (the arena is convex, so a shift between two places
//    inside stays inside), and sweeps on with an end or the middle of its sampling line over one of
//    the nearest unswept cells: a line laid along an edge slides into the corner's tip.
// No parameter is a length of the arena: the lookahead and the back-off are in line lengths, and
// the lookahead grows with the longest leg flown.
#pragma once

#include "swarmsweep/controllers/edge_memory.hpp"
#include "swarmsweep/controllers/formation.hpp"
#include "swarmsweep/controllers/sons_sweep.hpp"
#include "swarmsweep/controllers/swept_memory.hpp"

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

namespace swarmsweep::controllers {

struct SonsArwParams {
  bool keep_inside = true;
  double inside_margin_m = 0.2;   // near enough an edge to sweep its cells, and a corner's
  bool pivot_turns = true;
  double turn_tip_speed_m_s = 1.25;  // speed of the node farthest from the pivot; above the
                                    // sampling speed the turn pauses sampling
  int pause_lead_steps = 4;         // hold still this long before a paused turn (as SoNS-RW)
  bool sample_near_pivot = true;    // in a paused turn, nodes still slow enough keep sampling
  bool edge_strips = true;
  bool fresh_heading = true;
  int heading_candidates = 12;
  double reverse_exclusion_deg = 30;  // no new heading this close to the way back
  double memory_cell_m = 1.0;
  double memory_horizon_s = 300;  // ground swept this long ago counts as fresh again...
  double revisit_value = 0.2;      // ... worth this much of ground never swept
  bool restrip = true;             // in the tail (memory grows < 2 % in memory_horizon_s), strips are due again
  bool observed_memory = true;     // remember where the sampling UAVs were seen, not the formation's places
  bool shift_back = true;          // a candidate: shift along the edge by the line's length, sweep back
  bool crab_legs = true;
  double crab_max_deg = 60;        // a crab leg's travel this far off the line's normal at most
  bool fresh_targets = false;     // off: on the training arenas it helped the random ones and cost square-80 two runs
  int target_candidates = 6;       // the nearest unswept cells aimed at, a quarter line apart at least
  double corner_margin_m = 0.05;   // a corner's tip is visited this near both its edges
  double lookahead_lines = 2;     // a leg's ground is scored this many line lengths ahead at most,
                                  // or as far as the longest leg flown, where no edge is known
  double min_leg_m = 2.0;         // a heading whose leg would end sooner is not taken
  double overshoot_m = 0.95;      // keep_inside off: the leg ends once the brain is this far out (SoNS-RW)
  double edge_match_deg = 3;      // sightings this close in angle and line are one edge
  double edge_match_m = 1.5;
  double max_accel_m_s2 = 2.0;    // the formation's braking, for ending a leg in time
  double max_backoff_lines = 0.75;  // a line with no room to turn backs off, this many line lengths at
                                    // most: out of a corner along its bisector, else the way it came
};

class AdaptiveWalkSweep : public SweepBehaviour {
 public:
  enum class Phase { Leg, BackOff, Pause, Turn, Approach };
  struct Pose {
    Eigen::Vector2d position{0, 0};  // the brain's, odometry frame
    double yaw = 0;
  };
  // One way to start a new leg: rotate the line about a node to `yaw`, then fly along `heading`
  // (across the line, or crabwise with the line parallel to an edge).
  struct Turn {
    Eigen::Vector2d pivot{0, 0};  // body frame (the brain is 0)
    double rotation = 0;          // rad, counter-clockwise positive
    double yaw = 0;      // the line's yaw on the leg, odometry frame
    double heading = 0;  // the new leg's direction, odometry frame
    bool strip = false;
    double backoff_m = 0;            // first fly back this far along `back` (odometry frame)
    Eigen::Vector2d back{0, 0};
    double time_s = 0, leg_m = 0, fresh = 0;
    double approach_m = 0;           // after the turn, fly this far along `approach` (odometry frame)
    Eigen::Vector2d approach{0, 0};
    bool targeted = false;          // fresh_targets: aimed at target_cell (a memory key)
    std::int64_t target_cell = 0;
    double value(double speed) const { return fresh / (time_s + leg_m / speed + 1e-9); }
  };

  AdaptiveWalkSweep(const SonsArwParams& p, double speed_m_s, const Formation& formation);
  void hear(const std::vector<hal::BoundaryDetection>& member_edges) override { heard_ = &member_edges; }
  BrainMotion step(hal::Robot& robot) override;

  Phase phase() const { return phase_; }
  const Pose& pose() const { return pose_; }
  const EdgeMemory& edges() const { return edges_; }
  EdgeMemory& edges() { return edges_; }
  SweptMemory& swept() { return swept_; }
  Eigen::Vector2d node_position(const Pose& pose, int node) const;
  // The smallest signed distance of any node to `edge` with the brain at `pose`.
  double line_clearance(const KnownEdge& edge, const Pose& pose) const;
  // Whether rotating by `rotation` about `pivot` keeps every node at least min(the line's clearance
  // now, inside_margin_m) inside every edge met.
  bool keeps_inside(const Pose& from, const Eigen::Vector2d& pivot, double rotation) const;
  // How far the line can fly along `direction` before a node comes within the margin of an edge met.
  double room_ahead(const Pose& from, const Eigen::Vector2d& direction) const;
  // Where a node visits each corner of the edges met: corner_margin_m from both edges.
  std::vector<Eigen::Vector2d> corner_tips() const;
  // The new leg after a leg along `travel` (odometry frame) ended at edge `met`: a strip along it,
  // or the best of the random headings; none if no heading leaves room for a leg.
  std::optional<Turn> plan(const Pose& from, const Eigen::Vector2d& travel, std::optional<std::size_t> met,
                           double time_s, hal::Random& rng);

 private:
  std::optional<Turn> best_turn_to(const Pose& from, const Eigen::Vector2d& back, double heading, double time_s,
                                   double min_leg_m) const;
  std::optional<Turn> best_turn_from(const Pose& from, double heading, double time_s, double min_leg_m) const;
  struct Target {
    Eigen::Vector2d point{0, 0};
    std::int64_t key = 0;
    bool corner = false;
  };
  std::optional<Turn> best_targeted(const Pose& from, double time_s, const std::vector<Target>& targets) const;
  // The corners not yet visited, then the nearest cells never swept; `never` counts those cells.
  std::vector<Target> unswept_targets(const Pose& from, double time_s, std::size_t& never) const;
  bool inside(const Pose& pose, double margin) const;
  double fresh_along(const Pose& from, const Eigen::Vector2d& direction, double length_m, double time_s) const;
  std::vector<double> leg_yaws(double heading) const;
  double lookahead() const { return std::max(p_.lookahead_lines * line_length_, longest_leg_m_); }
  Pose turned(const Pose& from, const Eigen::Vector2d& pivot, double rotation) const;
  double far_radius(const Eigen::Vector2d& pivot) const;
  // How long a turn by `rotation` about `pivot` takes, with the pause before it.
  double turn_seconds(const Eigen::Vector2d& pivot, double rotation) const;
  bool turn_paused() const { return p_.turn_tip_speed_m_s > speed_ * (1 + 1e-9); }
  std::optional<std::size_t> edge_ahead(hal::Robot& robot, const Eigen::Vector2d& travel) const;
  void remember(hal::Robot& robot);
  BrainMotion advance(hal::Robot& robot);
  BrainMotion leg_motion() const;
  BrainMotion begin_leg(hal::Robot& robot);
  // One step of a straight shift along `way`, `done_m` of `length_m` flown; none once it is flown.
  std::optional<BrainMotion> shift_motion(const Eigen::Vector2d& way, double length_m, double& done_m) const;
  BrainMotion start_leg_or_turn(hal::Robot& robot, const Eigen::Vector2d& travel, std::optional<std::size_t> met);

  SonsArwParams p_;
  double speed_;
  std::vector<Eigen::Vector2d> offsets_;   // every node's place in the brain's body frame
  std::vector<Eigen::Vector2d> sampling_;  // the sampling nodes' places
  std::vector<Eigen::Vector2d> pivots_;    // the brain, then the line's two ends
  std::vector<Eigen::Vector2d> aimers_;    // the sampling line's two ends and its middle
  EdgeMemory edges_;
  SweptMemory swept_;
  const std::vector<hal::BoundaryDetection>* heard_ = nullptr;
  Pose pose_;
  Phase phase_ = Phase::Leg;
  double leg_heading_ = 0;  // odometry frame
  bool started_ = false;
  bool planned_ = false;  // the first leg has been chosen
  Turn turn_;
  int pause_steps_ = 0;
  double backed_m_ = 0;
  double approached_m_ = 0;
  bool sampling_paused_ = false;
  double period_s_ = 0.1;
  double line_length_ = 0;   // between the line's two ends
  double sampling_altitude_ = 1.5;
  double longest_leg_m_ = 0;
  double leg_m_ = 0;         // flown on this leg so far
  std::size_t planned_edges_ = 0;  // edges known when the turn was planned
  double growth_since_s_ = 0;      // the memory held growth_cells_ cells then
  std::size_t growth_cells_ = 0;
  mutable std::vector<std::int64_t> cells_;  // fresh_along's scratch
  std::unordered_map<std::int64_t, int> aimed_;  // targeted legs aimed at each cell so far
  std::vector<Eigen::Vector2d> visited_tips_;    // corner tips a sampling UAV was seen at
};

}  // namespace swarmsweep::controllers
