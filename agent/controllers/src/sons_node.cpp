#include "swarmsweep/controllers/sons_node.hpp"

#include "swarmsweep/controllers/sons_message.hpp"
#include "swarmsweep/hal/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmsweep::controllers {

namespace {
constexpr std::int64_t kForgetHeardSteps = 10;

Eigen::Vector2d clamp_norm(const Eigen::Vector2d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector2d(v * (limit / n)) : v;
}
}  // namespace

SonsNode::SonsNode(const SonsParams& params, const Formation& formation) : p_(params), formation_(formation) {}

void SonsNode::init(hal::Robot& robot) {
  robot_ = &robot;
  radio_ = &robot.require(robot.radio(), "radio", "SoNS");
  positioning_ = &robot.require(robot.relative_positioning(), "relative-positioning sensor", "SoNS");
  if (radio_->max_payload_bytes() < 48) throw hal::MissingDevice("SoNS needs radio payloads of 48 bytes");
  own_rank_ = robot.id() == p_.brain_id ? std::numeric_limits<std::uint32_t>::max()
                                         : static_cast<std::uint32_t>(robot.random().next() >> 33);
  brain_ = robot.id();
  sons_rank_ = own_rank_;
}

bool SonsNode::outranks(std::uint32_t rank, int brain) const {
  return rank > sons_rank_ || (rank == sons_rank_ && brain < brain_);
}

std::optional<hal::NeighbourPose> SonsNode::seen(int id) const {
  for (const auto& n : positioning_->neighbours()) {
    if (n.id == id) return n;
  }
  return std::nullopt;
}

std::map<int, int> SonsNode::child_nodes() const {
  std::map<int, int> out;
  for (const auto& [id, c] : children_) out[id] = c.node;
  return out;
}

void SonsNode::become_brain(const char* why) {
  robot_->log().info("SoNS agent {}: {} at step {}: now the brain of a sub-SoNS", robot_->id(), why, robot_->clock().step());
  parent_ = -1;
  node_ = 0;
  sons_rank_ = own_rank_;
  brain_ = robot_->id();
  go_ = false;
  paused_ = false;
}

void SonsNode::update_hierarchy() {
  const auto state = robot_->flight().state();
  odometry_ += hal::rotate(state.body_velocity.head<2>(), state.yaw) * robot_->clock().period_s();
  listen();
  check_parent();
  join_or_hand_over();
  allocate();
}

void SonsNode::listen() {
  const auto now = robot_->clock().step();
  const int me = robot_->id();
  double nearest_higher = std::numeric_limits<double>::infinity();
  higher_member_ = -1;
  contested_ = false;
  member_edges_.clear();
  // Most messages need only their header; the lists are decoded where they are read.
  for (const auto& m : radio_->received()) {
    const auto header = SonsMessage::decode_header(m.payload);
    if (!header) continue;
    const SonsMessage::Header* msg = &*header;
    if (msg->edges > 0 && is_brain() && msg->brain == brain_ && SonsMessage::decode(m.payload, heard_message_)) {
      gather_edges(m.sender, heard_message_);
    }
    if (msg->brain != brain_ && msg->brain != me && outranks(msg->sons_rank, msg->brain)) {
      higher_heard_step_ = now;
      contested_ = true;
      const auto pose = seen(m.sender);
      if (pose && pose->position.norm() < nearest_higher) {
        nearest_higher = pose->position.norm();
        higher_member_ = m.sender;
        higher_seen_at_ = odometry_ + hal::rotate(pose->position.head<2>(), robot_->flight().state().yaw);
      }
    }
    Heard& h = heard_[m.sender];
    h = {msg->node, msg->brain, msg->sons_rank, msg->flags, {msg->vx, msg->vy}, msg->yaw_rate, now};
    if (m.sender == parent_) {
      parent_heard_ = now;
      sons_rank_ = msg->sons_rank;
      brain_ = msg->brain;
      go_ = msg->flags & SonsMessage::Go;
      paused_ = msg->flags & SonsMessage::Paused;
      if (msg->assignments > 0) SonsMessage::decode(m.payload, heard_message_);
      else heard_message_.assignments.clear();
      for (const auto& [child, node] : heard_message_.assignments) {
        if (child != me) continue;
        if (node == SonsMessage::kReleased) become_brain("released by its parent");
        else if (node < formation_.size()) node_ = node;  // a node outside our formation is not ours
      }
    }
    if (msg->parent == me) {
      auto [it, fresh] = children_.try_emplace(m.sender);
      if (fresh) {
        it->second.node = msg->node;  // a child arriving by hand-over keeps its node
        it->second.joined = now;
      }
      it->second.last_heard = now;
      it->second.subtree_count = msg->subtree_count;
      it->second.settled = msg->flags & SonsMessage::Settled;
      it->second.contested = msg->flags & SonsMessage::Contested;
    } else {
      children_.erase(m.sender);
    }
  }
  for (auto it = heard_.begin(); it != heard_.end();) {
    it = now - it->second.step > kForgetHeardSteps ? heard_.erase(it) : std::next(it);
  }
  for (auto it = children_.begin(); it != children_.end();) {
    it = now - it->second.last_heard > p_.child_timeout_steps ? children_.erase(it) : std::next(it);
  }
  // A higher-ranked SoNS heard anywhere below us is news for the brain: it is not independent, and
  // it heads that way before the two SoNSs gather out of each other's range.
  contested_child_ = -1;
  for (const auto& [id, c] : children_) {
    if (!c.contested || c.last_heard != now) continue;
    contested_ = true;
    if (contested_child_ < 0) contested_child_ = id;
  }
  if (contested_) higher_heard_step_ = now;
}

void SonsNode::gather_edges(int sender, const SonsMessage& msg) {
  const auto pose = seen(sender);
  if (!pose) return;
  // The report is a step old and the sender has flown its command since: a turning line's ends
  // move 0.3 m and 1 degree in a step.
  const double dt = robot_->clock().period_s();
  const Eigen::Vector2d moved = dt * Eigen::Vector2d(msg.vx, msg.vy);
  for (const auto& e : msg.edges) {
    const double distance_now = e.distance + e.inward_normal.dot(moved);
    const Eigen::Vector2d n = hal::rotate(e.inward_normal, pose->yaw - msg.yaw_rate * dt);
    member_edges_.push_back({distance_now - n.dot(pose->position.head<2>()), n});
  }
}

void SonsNode::check_parent() {
  if (parent_ < 0) return;
  const auto now = robot_->clock().step();
  if (seen(parent_)) parent_seen_ = now;
  if (now - parent_heard_ > p_.parent_timeout_steps || now - parent_seen_ > p_.parent_timeout_steps) {
    become_brain("lost its parent");
  }
}

void SonsNode::join_or_hand_over() {
  const auto now = robot_->clock().step();
  const int me = robot_->id();
  if (is_brain()) {
    // Accept the nearest recruiter of a higher-ranked SoNS.
    int best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (const auto& [id, h] : heard_) {
      if (h.step != now || h.node < 0 || !(h.flags & SonsMessage::Recruiting)) continue;
      if (h.brain == me || !outranks(h.sons_rank, h.brain)) continue;
      const auto pose = seen(id);
      if (!pose || pose->position.norm() >= best_distance) continue;
      best = id;
      best_distance = pose->position.norm();
    }
    if (best >= 0) {
      const Heard& h = heard_[best];
      parent_ = best;
      node_ = -1;
      parent_heard_ = parent_seen_ = joined_ = now;
      sons_rank_ = h.sons_rank;
      brain_ = h.brain;
      higher_seen_at_.reset();  // that SoNS is ours now: an orphan later must not fly back to it
    }
    return;
  }
  // Hand-over: a node allocated deeper than our parent's node moves to the holder of its parent node.
  if (node_ < 0) return;
  const int wanted = formation_.node(node_).parent;
  const auto parent_it = heard_.find(parent_);
  if (parent_it != heard_.end() && parent_it->second.node == wanted) return;
  for (const auto& [id, h] : heard_) {
    if (h.step == now && h.node == wanted && h.brain == brain_ && seen(id)) {
      parent_ = id;
      parent_heard_ = parent_seen_ = now;
      return;
    }
  }
}

void SonsNode::allocate() {
  recruiting_ = false;
  subtree_count_ = 1;
  if (node_ < 0) return;
  const auto now = robot_->clock().step();
  // Who holds which node of our SoNS, as far as we hear (by node; -1: no one). Tables by node,
  // not maps: this runs every step on every node.
  const int nodes = formation_.size();
  holder_.assign(static_cast<std::size_t>(nodes), -1);
  holder_[node_] = robot_->id();
  for (const auto& [id, h] : heard_) {
    if (h.brain == brain_ && h.node >= 0 && h.node < nodes && now - h.step <= 1 && !children_.count(id) &&
        holder_[h.node] < 0) {
      holder_[h.node] = id;
    }
  }
  const auto held = [this](int n) { return n >= 0 && holder_[n] >= 0; };
  const auto& subtree = formation_.subtree(node_);
  mine_.assign(static_cast<std::size_t>(nodes), 0);
  for (int n : subtree) mine_[n] = 1;
  // Children keep their node while it is below us, reachable, and not claimed twice.
  taken_.assign(static_cast<std::size_t>(nodes), 0);
  for (auto& [id, c] : children_) {
    if (c.node < 0) continue;
    if (c.node >= nodes || !mine_[c.node]) {
      c.node = -1;
      continue;
    }
    const int parent_node = formation_.node(c.node).parent;
    const bool reachable = parent_node == node_ || held(parent_node);
    const bool conflict = taken_[c.node] || (held(c.node) && holder_[c.node] != id);
    if (!reachable || conflict) c.node = -1;
    else taken_[c.node] = 1;
  }
  free_nodes_.clear();
  std::size_t unreachable_free = 0;
  for (int n : subtree) {
    if (taken_[n] || held(n)) continue;
    const int parent_node = formation_.node(n).parent;
    if (parent_node == node_ || held(parent_node) || taken_[parent_node]) free_nodes_.push_back(n);
    else ++unreachable_free;
  }
  // Greedy minimum distance, shallowest nodes first, so that parents are filled before children.
  for (;;) {
    double best = std::numeric_limits<double>::infinity();
    int best_child = -1, best_node = -1, best_depth = std::numeric_limits<int>::max();
    for (int n : free_nodes_) {
      const int d = formation_.depth(n);
      if (d > best_depth) continue;
      const Eigen::Vector2d target = formation_.offset_from(node_, n);
      const double dz = formation_.node(n).altitude - formation_.node(node_).altitude;
      for (auto& [id, c] : children_) {
        if (c.node >= 0) continue;
        const auto pose = seen(id);
        if (!pose) continue;
        const double cost = std::hypot((pose->position.head<2>() - target).norm(), pose->position.z() - dz);
        // A child already at a node takes it at once; others wait a little for the right child.
        if (cost > p_.allocation_radius_m && now - c.joined < p_.allocation_patience_steps) continue;
        if (d < best_depth || cost < best) {
          best_depth = d;
          best = cost;
          best_child = id;
          best_node = n;
        }
      }
    }
    if (best_child < 0) break;
    children_[best_child].node = best_node;
    free_nodes_.erase(std::find(free_nodes_.begin(), free_nodes_.end(), best_node));
  }
  std::size_t unassigned = 0;
  subtree_settled_ = own_settled_ || is_brain();
  for (const auto& [id, c] : children_) {
    if (c.node >= 0) subtree_count_ += c.subtree_count;
    else ++unassigned;
    subtree_settled_ = subtree_settled_ && c.node >= 0 && c.settled;
  }
  recruiting_ = free_nodes_.size() + unreachable_free > unassigned;
  full_ = free_nodes_.size() + unreachable_free == 0;
  if (is_brain()) {
    const bool complete = subtree_count_ >= formation_.size() && subtree_settled_;
    const bool independent = now - higher_heard_step_ > p_.independence_steps;
    if (independent && (complete || robot_->clock().time_s() >= p_.start_timeout_s)) go_ = true;
  }
}

Eigen::Vector2d SonsNode::approach(const Eigen::Vector2d& to) const {
  constexpr double kStandOff = 3.0;  // m: close enough to be recruited, clear of the others
  if (to.norm() <= kStandOff) return Eigen::Vector2d::Zero();
  return clamp_norm(p_.position_gain * (to - kStandOff * to.normalized()), p_.max_speed_m_s);
}

void SonsNode::act(const BrainMotion& brain_motion) {
  if (robot_->clock().step() % 50 == 0) {
    robot_->log().debug("SoNS agent {}: node {} parent {} brain {} subtree {} settled {} go {} children {} contested {} seen {}", robot_->id(),
                        node_, parent_, brain_, subtree_count_, subtree_settled_, go_, children_.size(), contested_, positioning_->neighbours().size());
  }
  auto& flight = robot_->flight();
  if (is_brain()) {
    if (go_) {
      commanded_velocity_ = brain_motion.velocity;
      commanded_yaw_rate_ = brain_motion.yaw_rate;
      paused_ = brain_motion.sampling_paused;
      flight.set_target_altitude(formation_.node(0).altitude);
    } else {
      // Not yet under way: move towards the nearest member of a higher-ranked SoNS, if one is in
      // sight, until one of its recruiters takes us (and our sub-SoNS) in.
      commanded_velocity_.setZero();
      commanded_yaw_rate_ = 0;
      paused_ = false;
      if (const auto pose = higher_member_ >= 0 ? seen(higher_member_) : std::nullopt) {
        // Head for that SoNS's brain, where the member's node says it is: the brain recruits
        // until its formation is full, while a member at the end of the line may not.
        const auto it = heard_.find(higher_member_);
        // Only a settled member's pose says where its brain is; an unsettled one may face anywhere.
        const bool placed = it != heard_.end() && it->second.node >= 0 && it->second.node < formation_.size() &&
                            (it->second.flags & SonsMessage::Settled);
        Eigen::Vector2d to = pose->position.head<2>();
        if (placed) to -= hal::rotate(formation_.offset_from(0, it->second.node), pose->yaw);
        commanded_velocity_ = approach(to);
      } else if (const auto child = contested_child_ >= 0 ? seen(contested_child_) : std::nullopt) {
        // Only a node below us hears the higher SoNS: move the whole formation its way.
        const Eigen::Vector2d to = child->position.head<2>();
        if (to.norm() > 1e-6) commanded_velocity_ = p_.speed_m_s * to.normalized();
      } else if (higher_seen_at_) {
        // Out of everyone's range: go back to where a higher SoNS was last seen (by odometry).
        const Eigen::Vector2d to = hal::rotate(*higher_seen_at_ - odometry_, -flight.state().yaw);
        commanded_velocity_ = approach(to);
        if (commanded_velocity_.isZero()) higher_seen_at_.reset();
      }
      flight.set_target_altitude(children_.empty() && node_ == 0 && parent_ < 0 ? flight.state().altitude
                                                                                : formation_.node(0).altitude);
    }
  } else {
    keep_formation(brain_motion);
  }
  flight.set_body_velocity(commanded_velocity_, commanded_yaw_rate_);
  // The camera samples only while the sampling rule holds: sampling altitude, sampling speed.
  const bool sampler = node_ >= 0 && formation_.node(node_).role == NodeRole::Sampling;
  const auto state = flight.state();
  // Commands are capped at speed * (1 + margin); the check allows twice that, so that a UAV flying
  // at its cap does not flicker on and off (each switch-on counts the current cell again).
  const bool valid = sampler && state.body_velocity.head<2>().norm() <= p_.speed_m_s * (1 + 2 * p_.sampling_speed_margin) &&
                     std::abs(state.altitude - formation_.node(node_).altitude) <= p_.settle_tolerance_m;
  robot_->payload().set_active(valid && go_ && (!paused_ || p_.sample_while_paused_if_slow));

  SonsMessage& msg = said_;
  msg.assignments.clear();
  msg.edges.clear();
  if (p_.report_edges) {
    for (const auto& e : robot_->boundary_camera()->detections()) msg.edges.push_back(e);
    std::sort(msg.edges.begin(), msg.edges.end(), [](const auto& a, const auto& b) { return a.distance < b.distance; });
    if (msg.edges.size() > SonsMessage::kMaxEdges) msg.edges.resize(SonsMessage::kMaxEdges);
  }
  msg.node = static_cast<std::int8_t>(node_);
  msg.parent = static_cast<std::int16_t>(parent_);
  msg.sons_rank = sons_rank_;
  msg.brain = static_cast<std::int16_t>(brain_);
  msg.vx = static_cast<float>(commanded_velocity_.x());
  msg.vy = static_cast<float>(commanded_velocity_.y());
  msg.yaw_rate = static_cast<float>(commanded_yaw_rate_);
  msg.flags = (go_ ? SonsMessage::Go : 0) | (paused_ ? SonsMessage::Paused : 0) |
              (recruiting_ ? SonsMessage::Recruiting : 0) | (subtree_settled_ ? SonsMessage::Settled : 0) |
              (contested_ ? SonsMessage::Contested : 0);
  msg.subtree_count = static_cast<std::uint8_t>(std::min(subtree_count_, 255));
  // Children are told their nodes a few per message, in turns; those we cannot place are released
  // only when no node below us is left for them.
  // A node still waiting for its own place cannot place anyone: its children go and find recruiters.
  const bool full = full_ || node_ < 0;
  auto& all = assignment_list_;
  all.clear();
  for (const auto& [id, c] : children_) {
    const std::int8_t node = c.node >= 0 ? static_cast<std::int8_t>(c.node) : (full ? SonsMessage::kReleased : SonsMessage::kUnassigned);
    all.emplace_back(static_cast<std::int16_t>(id), node);
  }
  const std::size_t per_message = SonsMessage::max_assignments(msg.edges.size());
  for (std::size_t k = 0; k < std::min(all.size(), per_message); ++k) {
    msg.assignments.push_back(all[(assignment_cursor_ + k) % all.size()]);
  }
  assignment_cursor_ = all.empty() ? 0 : (assignment_cursor_ + per_message) % all.size();
  msg.encode(said_bytes_);
  radio_->broadcast(said_bytes_, 10.0);
}

void SonsNode::keep_formation(const BrainMotion&) {
  auto& flight = robot_->flight();
  const auto parent_heard = heard_.find(parent_);
  const auto pose = seen(parent_);
  const int parent_node = parent_heard != heard_.end() ? parent_heard->second.node : -1;
  own_settled_ = false;
  formation_error_m_ = std::numeric_limits<double>::quiet_NaN();
  if (node_ < 0 || !pose || parent_node < 0 || !(parent_node == node_ || formation_.is_ancestor(parent_node, node_))) {
    // Not placed yet: wait where we are while the parent picks the best-placed child for each node,
    // then stay near the parent, which may be on its way to its own place.
    const bool waited = robot_->clock().step() - joined_ > p_.allocation_patience_steps;
    commanded_velocity_ = pose && waited ? approach(pose->position.head<2>()) : Eigen::Vector2d::Zero();
    commanded_yaw_rate_ = 0;
    if (node_ >= 0) flight.set_target_altitude(formation_.node(node_).altitude);
    else flight.set_target_altitude(flight.state().altitude);
    return;
  }
  const Heard& ph = parent_heard->second;
  const double psi = pose->yaw;  // parent's heading relative to ours
  const hal::Rotation to_ours(psi);  // one sine and cosine for the offset and the feedforward
  const Eigen::Vector2d offset = to_ours(formation_.offset_from(parent_node, node_));
  const Eigen::Vector2d target = pose->position.head<2>() + offset;
  formation_error_m_ = target.norm();
  own_settled_ = parent_node == formation_.node(node_).parent && target.norm() < p_.settle_tolerance_m &&
                 std::abs(flight.state().altitude - formation_.node(node_).altitude) < p_.settle_tolerance_m &&
                 std::abs(psi) < hal::deg2rad(2);
  const Eigen::Vector2d feedforward = to_ours(ph.velocity) + ph.yaw_rate * Eigen::Vector2d(-offset.y(), offset.x());
  const bool sampling = formation_.node(node_).role == NodeRole::Sampling && go_ && !paused_;
  const double limit = sampling ? p_.speed_m_s * (1 + p_.sampling_speed_margin) : p_.max_speed_m_s;
  commanded_velocity_ = clamp_norm(feedforward + p_.position_gain * target, limit);
  const double max_rate = hal::deg2rad(p_.max_yaw_rate_deg_s);
  commanded_yaw_rate_ = std::clamp(ph.yaw_rate + p_.yaw_gain * psi, -max_rate, max_rate);
  flight.set_target_altitude(formation_.node(node_).altitude);
}

}  // namespace swarmsweep::controllers
