// The part of SoNS that every node runs, whatever its role (after Zhu et al.): self-organisation
// into one hierarchy over the radio and relative positioning, allocation of the target formation
// down the tree, formation keeping relative to the parent, and self-healing when a parent is lost.
#pragma once

#include "swarmsweep/controllers/formation.hpp"
#include "swarmsweep/controllers/id_map.hpp"
#include "swarmsweep/controllers/sons_message.hpp"
#include "swarmsweep/hal/robot.hpp"

#include <limits>
#include <map>
#include <optional>

namespace swarmsweep::controllers {

struct SonsParams {
  int brain_id = 0;  // forced brain (highest rank); -1 = none, the highest random rank wins
  CaterpillarParams formation;
  double speed_m_s = 1.0;          // target sampling velocity
  double sampling_speed_margin = 0.005;  // sampling UAVs never exceed speed * (1 + margin)
  double max_speed_m_s = 3.0;
  double position_gain = 1.0;      // 1/s
  double yaw_gain = 1.0;           // 1/s
  double max_yaw_rate_deg_s = 90;
  int parent_timeout_steps = 5;    // parent unheard or unseen this long: dropped
  int child_timeout_steps = 5;
  double start_timeout_s = 60;     // the brain sets off then even if the formation is not complete
  double settle_tolerance_m = 0.1;  // a node is settled within this of its target pose
  int independence_steps = 50;      // a brain that has not heard a higher-ranked SoNS this long may set off
  double allocation_radius_m = 0.5;  // a child this close to a free node gets it at once
  int allocation_patience_steps = 10;  // otherwise it waits this long for a better-placed child
  // sons-arw only (both false for the paper's methods, whose messages and sampling they would change):
  bool report_edges = false;  // every node broadcasts the edges its camera sees; the brain gathers them
  bool sample_while_paused_if_slow = false;  // a paused sampling node still samples while its own
                                             // speed and altitude meet the sampling rule
};

// What the brain's behaviour asks of the whole SoNS for this step.
struct BrainMotion {
  Eigen::Vector2d velocity{0, 0};  // brain's body frame
  double yaw_rate = 0;
  bool sampling_paused = false;
};

class SonsNode {
 public:
  SonsNode(const SonsParams& params, const Formation& formation);
  void init(hal::Robot& robot);

  // Phase 1 of a step: read the radio, keep or drop the parent, recruit, allocate children.
  void update_hierarchy();
  bool is_brain() const { return parent_ < 0; }
  bool go() const { return go_; }  // the formation is complete (or the start timeout passed)
  // Phase 2: fly (the brain follows `brain_motion`, others keep formation), sample, broadcast.
  void act(const BrainMotion& brain_motion);

  int node() const { return node_; }
  int parent() const { return parent_; }
  // Distance from its place relative to its parent at the last step, while keeping formation; else NaN.
  double formation_error_m() const { return formation_error_m_; }
  int subtree_count() const { return subtree_count_; }
  std::map<int, int> child_nodes() const;  // child id -> assigned node
  // With report_edges, at the brain: the edges its members reported this step, in the brain's body
  // frame (distance = the brain's signed distance to the edge's line). Its own camera's are not in it.
  const std::vector<hal::BoundaryDetection>& member_edges() const { return member_edges_; }

 private:
  // What a node keeps of each neighbour's last message: only what its rules read (a field stored
  // and never read cost a store-forwarding stall per message, the byte beside it read back with it).
  struct Heard {
    int node = -1, brain = -1;
    std::uint32_t sons_rank = 0;
    std::uint8_t flags = 0;
    Eigen::Vector2d velocity{0, 0};
    double yaw_rate = 0;
    std::int64_t step = -1;
  };
  struct Child {
    int node = -1;
    int subtree_count = 1;
    bool settled = false;
    bool contested = false;
    std::int64_t last_heard = 0;
    std::int64_t joined = 0;
  };

  void become_brain(const char* why);
  bool outranks(std::uint32_t rank, int brain) const;
  std::optional<hal::NeighbourPose> seen(int id) const;
  void listen();
  void gather_edges(int sender, const SonsMessage& msg);
  void check_parent();
  void join_or_hand_over();
  void allocate();
  void keep_formation(const BrainMotion& brain_motion);
  Eigen::Vector2d approach(const Eigen::Vector2d& to) const;  // body-frame velocity to stand off `to`

  SonsParams p_;
  Formation formation_;
  hal::Robot* robot_ = nullptr;
  hal::Radio* radio_ = nullptr;
  const hal::RelativePositioning* positioning_ = nullptr;

  std::uint32_t own_rank_ = 0;
  std::uint32_t sons_rank_ = 0;
  int brain_ = -1;
  int node_ = 0;
  int parent_ = -1;
  std::int64_t parent_heard_ = 0, parent_seen_ = 0, joined_ = 0;  // joined_: step we accepted our parent
  IdMap<Heard> heard_;
  IdMap<Child> children_;
  int subtree_count_ = 1;
  bool go_ = false;
  bool paused_ = false;
  double formation_error_m_ = std::numeric_limits<double>::quiet_NaN();
  bool recruiting_ = false;
  bool full_ = false;  // no free node left below us: unplaced children are released
  bool own_settled_ = false;
  std::int64_t higher_heard_step_ = -1000000;  // last step a member of a higher-ranked SoNS was heard
  int higher_member_ = -1;                      // the nearest such member seen in that step
  bool contested_ = false;  // we or a node below us hear a higher-ranked SoNS (relayed up to the brain)
  int contested_child_ = -1;  // a child that relays it this step
  Eigen::Vector2d odometry_{0, 0};                // own displacement since start, odometry frame
  std::optional<Eigen::Vector2d> higher_seen_at_;  // where a higher SoNS member was last seen, same frame
  std::size_t assignment_cursor_ = 0;           // children are told their nodes in turns
  bool subtree_settled_ = false;
  Eigen::Vector2d commanded_velocity_{0, 0};
  double commanded_yaw_rate_ = 0;
  // Storage reused step to step (no allocation per message).
  SonsMessage heard_message_, said_;
  hal::Payload said_bytes_;
  std::vector<int> holder_, free_nodes_;  // allocate(): agent holding each node as heard; nodes to fill
  std::vector<char> mine_, taken_;        // allocate(): nodes below ours; nodes our children keep
  std::vector<std::pair<std::int16_t, std::int8_t>> assignment_list_;
  std::vector<hal::BoundaryDetection> member_edges_;
};

}  // namespace swarmsweep::controllers
