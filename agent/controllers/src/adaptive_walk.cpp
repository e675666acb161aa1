#include "swarmsweep/controllers/adaptive_walk.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmsweep::controllers {

using hal::heading_vector;
using hal::rotate;
using hal::wrap_angle;

namespace {
constexpr double kHeadingTolerance = 0.5 * M_PI / 180;
constexpr double kCheckStep = 2 * M_PI / 180;  // a turn's path is checked every 2 degrees
// A leg this close to parallel to an edge (the sine of 0.06 degrees) runs along it: the reported
// edges' quantisation alone tilts them by up to a hundredth of a degree.
constexpr double kParallel = 1e-3;
constexpr double kBackoffStep = 2.0;  // m: the back-offs tried before a turn
constexpr double kLeastLeg = 0.2;  // m: a leg out of a wedge, when no turn leaves room for min_leg_m
constexpr double kTailGrowth = 0.02;  // the memory grows less than this in memory_horizon_s: the tail
constexpr double kSamplingBand = 0.3;  // m: a UAV seen this near the sampling altitude is sampling
constexpr double kTipReach = 0.3;  // m: a sampling UAV seen this near a corner's tip has visited it
constexpr int kTipAttempts = 3;
constexpr double kShiftBraking = 0.5;      // m/s^2: an aimed shift slows down into its end...
constexpr double kLeastShiftSpeed = 0.1;   // m/s: ... to this speed at least     // legs aimed at one corner's tip at most
constexpr double kOutwardLeave = 0.26;  // sin 15 degrees: a line partly outside heads in at least this steeply
}  // namespace

AdaptiveWalkSweep::AdaptiveWalkSweep(const SonsArwParams& p, double speed_m_s, const Formation& formation)
    : p_(p), speed_(speed_m_s), edges_(p.edge_match_deg, p.edge_match_m), swept_(p.memory_cell_m, p.memory_horizon_s, p.revisit_value) {
  int left = 0, right = 0;
  for (int n = 0; n < formation.size(); ++n) {
    offsets_.push_back(formation.offset_from(0, n));
    if (formation.node(n).role == NodeRole::Sampling) {
      sampling_.push_back(offsets_.back());
      sampling_altitude_ = formation.node(n).altitude;
    }
    if (offsets_.back().y() > offsets_[left].y()) left = n;
    if (offsets_.back().y() < offsets_[right].y()) right = n;
  }
  line_length_ = (offsets_[left] - offsets_[right]).norm();
  if (!sampling_.empty()) {
    const auto by_y = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.y() < b.y(); };
    aimers_ = {*std::max_element(sampling_.begin(), sampling_.end(), by_y),
               *std::min_element(sampling_.begin(), sampling_.end(), by_y),
               *std::min_element(sampling_.begin(), sampling_.end(),
                                 [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.norm() < b.norm(); })};
  }
  pivots_ = {Eigen::Vector2d::Zero()};
  // Without keep_inside, a turn about an end could swing the brain around a corner, out of its
  // camera's sight of every edge: such a line turns about the brain, as SoNS-RW's does.
  if (p_.pivot_turns && p_.keep_inside) pivots_.insert(pivots_.end(), {offsets_[left], offsets_[right]});
}

Eigen::Vector2d AdaptiveWalkSweep::node_position(const Pose& pose, int node) const {
  return pose.position + rotate(offsets_[static_cast<std::size_t>(node)], pose.yaw);
}

double AdaptiveWalkSweep::line_clearance(const KnownEdge& edge, const Pose& pose) const {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < offsets_.size(); ++k) nearest = std::min(nearest, edge.distance(node_position(pose, static_cast<int>(k))));
  return nearest;
}

AdaptiveWalkSweep::Pose AdaptiveWalkSweep::turned(const Pose& from, const Eigen::Vector2d& pivot, double rotation) const {
  return {from.position + rotate(pivot, from.yaw) - rotate(pivot, from.yaw + rotation), wrap_angle(from.yaw + rotation)};
}

double AdaptiveWalkSweep::turn_seconds(const Eigen::Vector2d& pivot, double rotation) const {
  double s = std::abs(rotation) * far_radius(pivot) / p_.turn_tip_speed_m_s;
  if (turn_paused() && std::abs(rotation) >= kHeadingTolerance) s += p_.pause_lead_steps * period_s_;
  return s;
}

double AdaptiveWalkSweep::far_radius(const Eigen::Vector2d& pivot) const {
  double r = 1e-3;
  for (const auto& o : offsets_) r = std::max(r, (o - pivot).norm());
  return r;
}

bool AdaptiveWalkSweep::keeps_inside(const Pose& from, const Eigen::Vector2d& pivot, double rotation) const {
  const int checks = std::max(1, static_cast<int>(std::ceil(std::abs(rotation) / kCheckStep)));
  for (const auto& e : edges_.edges()) {
    // The line may come as near an edge as its nearest node already is (a turn about a node that
    // braked a little past the margin lays the line at that node's distance), never nearer.
    const double floor = std::min(p_.inside_margin_m, line_clearance(e, from)) - 1e-6;
    for (int i = 1; i <= checks; ++i) {
      if (line_clearance(e, turned(from, pivot, rotation * i / checks)) < floor) return false;
    }
  }
  return true;
}

double AdaptiveWalkSweep::room_ahead(const Pose& from, const Eigen::Vector2d& direction) const {
  double room = lookahead();
  for (const auto& e : edges_.edges()) {
    const double closing = -e.normal.dot(direction);
    if (closing <= 1e-9) continue;
    room = std::min(room, (line_clearance(e, from) - p_.inside_margin_m) / closing);
  }
  return std::max(0.0, room);
}

bool AdaptiveWalkSweep::inside(const Pose& pose, double margin) const {
  return std::all_of(edges_.edges().begin(), edges_.edges().end(),
                     [&](const KnownEdge& e) { return line_clearance(e, pose) >= margin - 1e-6; });
}

std::vector<Eigen::Vector2d> AdaptiveWalkSweep::corner_tips() const {
  std::vector<Eigen::Vector2d> tips;
  const auto& known = edges_.edges();
  for (std::size_t i = 0; i < known.size(); ++i) {
    for (std::size_t j = i + 1; j < known.size(); ++j) {
      const Eigen::Vector2d &a = known[i].normal, &b = known[j].normal;
      const double det = a.x() * b.y() - a.y() * b.x();
      if (std::abs(det) < kParallel) continue;
      // Where both edges' lines are corner_margin_m away: a . p + offset_a = m, b . p + offset_b = m.
      const double ra = p_.corner_margin_m - known[i].offset, rb = p_.corner_margin_m - known[j].offset;
      const Eigen::Vector2d tip((ra * b.y() - rb * a.y()) / det, (a.x() * rb - b.x() * ra) / det);
      if (edges_.clearance(tip) >= p_.corner_margin_m - 1e-6) tips.push_back(tip);  // a corner of the edges met
    }
  }
  return tips;
}

std::vector<AdaptiveWalkSweep::Target> AdaptiveWalkSweep::unswept_targets(const Pose& from, double time_s,
                                                                          std::size_t& never) const {
  // The cells never swept within a lookahead of the brain and inside every edge met, each as the
  // nearest point of it a node may stand on; the nearest first, a quarter of the line apart.
  const double reach = lookahead(), c = p_.memory_cell_m;
  std::vector<Target> targets;
  for (const auto& tip : corner_tips()) {
    const auto key = swept_.key(tip);
    const bool visited = std::any_of(visited_tips_.begin(), visited_tips_.end(),
                                     [&](const Eigen::Vector2d& v) { return (v - tip).norm() < kTipReach; });
    const auto aimed = aimed_.find(key);
    if (!visited && (aimed == aimed_.end() || aimed->second < kTipAttempts) && (tip - from.position).norm() <= reach) {
      targets.push_back({tip, key, true});
    }
  }
  std::vector<std::pair<double, Eigen::Vector2d>> found;
  const auto lo = [&](double v) { return static_cast<std::int64_t>(std::floor((v - reach) / c)); };
  const auto hi = [&](double v) { return static_cast<std::int64_t>(std::floor((v + reach) / c)); };
  never = 0;
  for (auto ix = lo(from.position.x()); ix <= hi(from.position.x()); ++ix) {
    for (auto iy = lo(from.position.y()); iy <= hi(from.position.y()); ++iy) {
      Eigen::Vector2d q((static_cast<double>(ix) + 0.5) * c, (static_cast<double>(iy) + 0.5) * c);
      const auto key = swept_.key(q);
      if (edges_.clearance(q) < 0 || swept_.freshness_of(key, time_s) < 1 - 1e-9) continue;
      ++never;
      if (aimed_.count(key)) continue;
      for (int pass = 0; pass < 2; ++pass) {
        for (const auto& e : edges_.edges()) {
          const double d = e.distance(q);
          if (d < p_.inside_margin_m) q += (p_.inside_margin_m - d) * e.normal;
        }
      }
      if (swept_.key(q) != key || edges_.clearance(q) < p_.inside_margin_m - 1e-6) continue;  // no foothold in it
      found.emplace_back((q - from.position).squaredNorm(), q);
    }
  }
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const double apart = 0.25 * line_length_;
  const std::size_t corners = targets.size();
  for (const auto& f : found) {
    if (targets.size() - corners >= static_cast<std::size_t>(p_.target_candidates)) break;
    if (std::all_of(targets.begin() + static_cast<std::ptrdiff_t>(corners), targets.end(),
                    [&](const Target& t) { return (t.point - f.second).norm() >= apart; })) {
      targets.push_back({f.second, swept_.key(f.second), false});
    }
  }
  return targets;
}

std::optional<AdaptiveWalkSweep::Turn> AdaptiveWalkSweep::best_targeted(const Pose& from, double time_s,
                                                                         const std::vector<Target>& targets) const {
  std::optional<Turn> best;
  std::vector<double> yaws{from.yaw};
  for (const auto& e : edges_.edges()) {
    yaws.push_back(std::atan2(e.normal.y(), e.normal.x()));   // the line parallel to the edge
    yaws.push_back(std::atan2(e.normal.x(), -e.normal.y()));  // the line across it
  }
  for (const auto& target : targets) {
    const double margin = target.corner ? std::min(p_.corner_margin_m, p_.inside_margin_m) : p_.inside_margin_m;
    for (const double wanted : yaws) {
      // A rotation too small to turn is not turned: the line shifts at the yaw it has.
      const bool turning = std::abs(wrap_angle(wanted - from.yaw)) >= kHeadingTolerance;
      const double yaw = turning ? wanted : from.yaw, rotation = wrap_angle(yaw - from.yaw);
      for (const auto& aimer : aimers_) {
        const Eigen::Vector2d brain = target.point - rotate(aimer, yaw);
        const Pose at{brain, yaw}, shifted{brain, from.yaw};
        if (!inside(at, margin)) continue;
        // Shift, then turn at the target; else turn where the line is, then shift.
        const bool shift_first = inside(shifted, margin) && (!turning || keeps_inside(shifted, Eigen::Vector2d::Zero(), rotation));
        if (!shift_first && turning && !keeps_inside(from, Eigen::Vector2d::Zero(), rotation)) continue;
        const double shift = (brain - from.position).norm();
        const Eigen::Vector2d way = shift > 1e-9 ? Eigen::Vector2d((brain - from.position) / shift) : Eigen::Vector2d::Zero();
        const double turn_s = turn_seconds(Eigen::Vector2d::Zero(), rotation);
        for (const double sign : {1.0, -1.0}) {
          const Eigen::Vector2d direction = sign * heading_vector(yaw);
          Turn t;
          t.rotation = rotation;
          t.yaw = yaw;
          t.heading = std::atan2(direction.y(), direction.x());
          (shift_first ? t.backoff_m : t.approach_m) = shift;
          (shift_first ? t.back : t.approach) = way;
          t.time_s = shift / speed_ + turn_s;
          // A corner's tip is the whole visit (the next plan leads out of it); a cell is swept on through.
          t.leg_m = room_ahead(at, direction);
          if (!target.corner && t.leg_m < kLeastLeg) continue;
          if (target.corner && t.leg_m < kLeastLeg) t.leg_m = 0;  // the visit is the leg
          t.fresh = (target.corner ? 1 : 0) + (t.leg_m > 0 ? fresh_along(at, direction, t.leg_m, time_s + t.time_s) : 0);
          t.targeted = true;
          t.target_cell = target.key;
          if (t.fresh >= 1 && (!best || t.value(speed_) > best->value(speed_))) best = t;
        }
      }
    }
  }
  return best;
}

double AdaptiveWalkSweep::fresh_along(const Pose& from, const Eigen::Vector2d& direction, double length_m,
                                      double time_s) const {
  // Each cell once: a crab leg's nodes pass over the same cells.
  cells_.clear();
  for (const auto& o : sampling_) {
    const Eigen::Vector2d start = from.position + rotate(o, from.yaw);
    for (double s = 0.5 * p_.memory_cell_m; s < length_m; s += p_.memory_cell_m) {
      const Eigen::Vector2d q = start + s * direction;
      if (edges_.clearance(q) >= 0) cells_.push_back(swept_.key(q));
    }
  }
  std::sort(cells_.begin(), cells_.end());
  cells_.erase(std::unique(cells_.begin(), cells_.end()), cells_.end());
  double fresh = 0;
  for (const auto c : cells_) fresh += swept_.freshness_of(c, time_s);
  return fresh;
}

std::vector<double> AdaptiveWalkSweep::leg_yaws(double heading) const {
  // The line is the same whichever way it flies: body +x or -x along `heading`.
  std::vector<double> yaws{heading, wrap_angle(heading + M_PI)};
  if (!p_.crab_legs) return yaws;
  const double least = std::cos(hal::deg2rad(p_.crab_max_deg));
  const Eigen::Vector2d d = heading_vector(heading);
  for (const auto& e : edges_.edges()) {
    // The line along the edge: body x along its normal, whichever way flies nearer `heading`.
    const Eigen::Vector2d x = e.normal.dot(d) >= 0 ? e.normal : Eigen::Vector2d(-e.normal);
    const double c = x.dot(d);
    if (c < least || c > 1 - 1e-6) continue;  // too far off, or the ordinary leg
    yaws.push_back(std::atan2(x.y(), x.x()));
  }
  return yaws;
}

std::optional<AdaptiveWalkSweep::Turn> AdaptiveWalkSweep::best_turn_to(const Pose& from, const Eigen::Vector2d& back,
                                                                        double heading, double time_s,
                                                                        double min_leg_m) const {
  // Turning where the leg ended, else after backing off the way the line came (a shift that
  // gives the line room to turn, as in a tight corner or without pivot turns).
  const double room_back = room_ahead(from, back);
  for (double backoff = 0; backoff <= p_.max_backoff_lines * line_length_ + 1e-9; backoff += kBackoffStep) {
    if (backoff > room_back) break;
    const Pose shifted{from.position + backoff * back, from.yaw};
    auto t = best_turn_from(shifted, heading, time_s + backoff / speed_, min_leg_m);
    if (!t) continue;
    t->backoff_m = backoff;
    t->back = back;
    t->time_s += backoff / speed_;
    return t;
  }
  return std::nullopt;
}

std::optional<AdaptiveWalkSweep::Turn> AdaptiveWalkSweep::best_turn_from(const Pose& from, double heading,
                                                                          double time_s, double min_leg_m) const {
  std::optional<Turn> best;
  const Eigen::Vector2d direction = heading_vector(heading);
  for (const double yaw : leg_yaws(heading)) {
    const double rotation = wrap_angle(yaw - from.yaw);
    for (const auto& pivot : pivots_) {
      if (p_.keep_inside && !keeps_inside(from, pivot, rotation)) continue;
      Turn t;
      t.pivot = pivot;
      t.rotation = rotation;
      t.yaw = yaw;
      t.heading = heading;
      t.time_s = turn_seconds(pivot, rotation);
      const Pose after = turned(from, pivot, rotation);
      t.leg_m = room_ahead(after, direction);
      if (t.leg_m < min_leg_m) continue;
      t.fresh = p_.fresh_heading ? fresh_along(after, direction, t.leg_m, time_s + t.time_s) : 0;
      const bool better = !best || (p_.fresh_heading ? t.value(speed_) > best->value(speed_) : t.time_s < best->time_s);
      if (better) best = t;
    }
  }
  return best;
}

std::optional<AdaptiveWalkSweep::Turn> AdaptiveWalkSweep::plan(const Pose& from, const Eigen::Vector2d& travel,
                                                                std::optional<std::size_t> met, double time_s,
                                                                hal::Random& rng) {
  // Draw every candidate first, so that the random stream does not depend on which is taken.
  std::vector<double> headings(static_cast<std::size_t>(std::max(1, p_.heading_candidates)));
  for (auto& h : headings) h = rng.uniform(-M_PI, M_PI);
  const double exclusion = std::cos(M_PI - hal::deg2rad(p_.reverse_exclusion_deg));
  // A leg into an edge the line stands at has no room (room_ahead); one that a node is already
  // beyond (a line formed across an edge, as a scattered start may leave it) must head away from it.
  // If the line has no room to turn, it backs off away from the edges it is near (out of a corner
  // along its bisector), else the way it came.
  std::vector<Eigen::Vector2d> crossed;
  Eigen::Vector2d away = Eigen::Vector2d::Zero();
  for (const auto& e : edges_.edges()) {
    const double nearest = line_clearance(e, from);
    if (nearest < 0) crossed.push_back(e.normal);
    if (nearest < 2 * p_.inside_margin_m) away += e.normal;
  }
  const auto leaves = [&](const Eigen::Vector2d& d) {
    return std::all_of(crossed.begin(), crossed.end(), [&](const Eigen::Vector2d& n) { return n.dot(d) >= kOutwardLeave; });
  };
  const Eigen::Vector2d back = away.norm() > 1e-6 ? Eigen::Vector2d(away.normalized()) : Eigen::Vector2d(-travel);
  if (p_.crab_legs && p_.edge_strips && met && turn_.strip && crossed.empty()) {
    // A strip along one edge ended at the next: on into the corner, the line turned parallel to
    // the edge met, so that its end reaches the corner's tip.
    auto t = best_turn_from(from, std::atan2(travel.y(), travel.x()), time_s, p_.min_leg_m);
    if (t && t->fresh > 0 && std::abs(t->rotation) >= kHeadingTolerance) return t;
  }
  if (p_.edge_strips && met && !edges_.edges()[*met].stripped) {
    const Eigen::Vector2d n = edges_.edges()[*met].normal;
    std::optional<Turn> best;
    for (const Eigen::Vector2d& along : {Eigen::Vector2d(-n.y(), n.x()), Eigen::Vector2d(n.y(), -n.x())}) {
      if (!leaves(along)) continue;
      auto t = best_turn_to(from, back, std::atan2(along.y(), along.x()), time_s, p_.min_leg_m);
      if (!t) continue;
      t->strip = true;
      if (!best || (p_.fresh_heading ? t->value(speed_) > best->value(speed_) : false)) best = t;
    }
    if (best) {
      edges_.edge(*met).stripped = true;
      return best;
    }
  }
  std::optional<Turn> best;
  if (p_.shift_back && p_.fresh_heading && met && crossed.empty()) {
    // SoNS-BS's move among the candidates: shift along the edge by the line's length, then sweep
    // back beside the swath just swept (the next strip of a back-and-forth, in any convex arena).
    const Eigen::Vector2d n = edges_.edges()[*met].normal;
    const double reverse = std::atan2(-travel.y(), -travel.x());
    for (const Eigen::Vector2d& along : {Eigen::Vector2d(-n.y(), n.x()), Eigen::Vector2d(n.y(), -n.x())}) {
      const double shift = std::min(line_length_, room_ahead(from, along));
      if (shift < kBackoffStep) continue;
      const Pose shifted{from.position + shift * along, from.yaw};
      auto t = best_turn_from(shifted, reverse, time_s + shift / speed_, p_.min_leg_m);
      if (!t) continue;
      t->backoff_m = shift;
      t->back = along;
      t->time_s += shift / speed_;
      if (!best || t->value(speed_) > best->value(speed_)) best = t;
    }
  }
  for (double h : headings) {
    const Eigen::Vector2d d = heading_vector(h);
    if (d.dot(travel) <= exclusion || !leaves(d)) continue;
    auto t = best_turn_to(from, back, h, time_s, p_.min_leg_m);
    if (!t) continue;
    if (!p_.fresh_heading) return t;
    if (!best || t->value(speed_) > best->value(speed_)) best = t;
  }
  if (p_.fresh_targets && p_.fresh_heading && crossed.empty()) {
    // The tail: less ground never swept nearby than a line's width of it. What is left (the corners'
    // tips, scattered cells) is aimed at directly, before any ground swept once is swept again.
    std::size_t never = 0;
    const auto targets = unswept_targets(from, time_s, never);
    if (never < sampling_.size()) {
      if (auto t = best_targeted(from, time_s, targets)) return t;
    }
  }
  if (best) return best;
  // No random heading has room (they were few, or the corner is tight): every 10 degrees, the
  // longest leg outside the excluded sector, else the longest leg at all, else any turn that keeps
  // the line inside (a short leg out of a wedge; the next stop plans again).
  for (const int pass : {0, 1, 2}) {
    for (int i = 0; i < 72; ++i) {
      const double h = wrap_angle(std::atan2(travel.y(), travel.x()) + M_PI + i * M_PI / 36);
      const Eigen::Vector2d d = heading_vector(h);
      if ((pass == 0 && d.dot(travel) <= exclusion) || !leaves(d)) continue;
      auto t = best_turn_to(from, back, h, time_s, pass < 2 ? p_.min_leg_m : kLeastLeg);
      if (t && (!best || t->leg_m > best->leg_m)) best = t;
    }
    if (best) return best;
  }
  return best;
}

std::optional<std::size_t> AdaptiveWalkSweep::edge_ahead(hal::Robot& robot, const Eigen::Vector2d& travel) const {
  if (!p_.keep_inside) {
    // The paper's rule: once the brain itself is overshoot_m beyond an edge it flies out of (an
    // edge its camera has seen: once 4 m out, the camera no longer sees it).
    for (std::size_t i = 0; i < edges_.edges().size(); ++i) {
      const auto& e = edges_.edges()[i];
      if (-e.normal.dot(travel) > kParallel && e.distance(pose_.position) < -p_.overshoot_m) return i;
    }
    return std::nullopt;
  }
  // One step's travel and the braking distance ahead of the margin.
  const double v = speed_;
  const double ahead = 2 * v * robot.clock().period_s() + v * v / (2 * p_.max_accel_m_s2);
  std::optional<std::size_t> found;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < edges_.edges().size(); ++i) {
    const auto& e = edges_.edges()[i];
    const double closing = -e.normal.dot(travel);
    if (closing <= kParallel) continue;
    const double d = line_clearance(e, pose_);
    if (d - closing * ahead < p_.inside_margin_m && d < nearest) {
      nearest = d;
      found = i;
    }
  }
  return found;
}

void AdaptiveWalkSweep::remember(hal::Robot& robot) {
  const auto state = robot.flight().state();
  pose_.position += rotate(state.body_velocity.head<2>(), state.yaw) * robot.clock().period_s();
  pose_.yaw = state.yaw;
  const auto sighted = [&](const hal::BoundaryDetection& d) {
    edges_.observe(pose_.position, d.distance, rotate(d.inward_normal, pose_.yaw));
  };
  for (const auto& d : robot.boundary_camera()->detections()) sighted(d);
  if (p_.keep_inside && heard_) {
    for (const auto& d : *heard_) sighted(d);
  }
  if (!sampling_paused_) {
    // Where the sampling UAVs the brain sees are, not where the formation says they should be: a
    // node that lags in a turn or falls short of a corner leaves its ground fresh.
    const double t = robot.clock().time_s();
    const auto* seen = p_.observed_memory ? robot.relative_positioning() : nullptr;
    int marked = 0;
    const auto tips = p_.fresh_targets && seen ? corner_tips() : std::vector<Eigen::Vector2d>{};
    if (seen) {
      const double below = sampling_altitude_ - state.altitude;
      for (const auto& n : seen->neighbours()) {
        if (std::abs(n.position.z() - below) > kSamplingBand) continue;
        const Eigen::Vector2d at = pose_.position + rotate(Eigen::Vector2d(n.position.head<2>()), pose_.yaw);
        swept_.mark(at, t);
        if (p_.fresh_targets) {
          for (const auto& tip : tips) {
            if ((at - tip).norm() < kTipReach) visited_tips_.push_back(tip);
          }
        }
        ++marked;
      }
    }
    if (marked == 0) {
      for (const auto& o : sampling_) swept_.mark(pose_.position + rotate(o, pose_.yaw), t);
    }
  }
}

BrainMotion AdaptiveWalkSweep::start_leg_or_turn(hal::Robot& robot, const Eigen::Vector2d& travel,
                                                 std::optional<std::size_t> met) {
  longest_leg_m_ = std::max(longest_leg_m_, leg_m_);
  leg_m_ = 0;
  if (p_.restrip && p_.edge_strips && robot.clock().time_s() - growth_since_s_ >= p_.memory_horizon_s) {
    // The tail: the memory has grown by less than kTailGrowth in memory_horizon_s. The edges and
    // corners, where random legs come last, are swept again.
    const bool tail = swept_.cells() < (1 + kTailGrowth) * static_cast<double>(growth_cells_);
    growth_since_s_ = robot.clock().time_s();
    growth_cells_ = swept_.cells();
    const auto& known = edges_.edges();
    if (tail && std::all_of(known.begin(), known.end(), [](const KnownEdge& e) { return e.stripped; })) {
      for (std::size_t i = 0; i < known.size(); ++i) edges_.edge(i).stripped = false;
    }
  }
  auto t = plan(pose_, travel, met, robot.clock().time_s(), robot.random());
  if (!t) {
    // No turn keeps the line inside and leaves room for a leg: turn about the brain to the heading
    // with the most room (the arena is narrower than the line, or odometry has drifted).
    Turn escape;
    for (int i = 0; i < 36; ++i) {
      const double h = wrap_angle(i * M_PI / 18);
      const double rotation = wrap_angle(h - pose_.yaw);
      const double room = room_ahead(turned(pose_, Eigen::Vector2d::Zero(), rotation), heading_vector(h));
      if (i == 0 || room > escape.leg_m) {
        escape.heading = h;
        escape.yaw = h;
        escape.rotation = rotation;
        escape.leg_m = room;
      }
    }
    robot.log().warn("SoNS-ARW step {}: no turn keeps the line inside; turning about the brain to the most room ({:.1f} m)",
                     robot.clock().step(), escape.leg_m);
    t = escape;
  }
  turn_ = *t;
  if (turn_.targeted) ++aimed_[turn_.target_cell];
  planned_edges_ = edges_.edges().size();
  robot.log().debug("SoNS-ARW step {}: at ({:.1f}, {:.1f}) yaw {:.1f}, edge {} of {}: turn {:.1f} deg about ({:.1f}, {:.1f}), leg {:.1f} m, fresh {:.0f}, shift {:.1f} m{}",
                    robot.clock().step(), pose_.position.x(), pose_.position.y(), hal::rad2deg(pose_.yaw),
                    met ? static_cast<int>(*met) : -1, edges_.edges().size(), hal::rad2deg(t->rotation), t->pivot.x(),
                    t->pivot.y(), t->leg_m, t->fresh, t->backoff_m + t->approach_m, t->strip ? " along the edge" : "");
  phase_ = turn_.backoff_m > 0 ? Phase::BackOff : turn_paused() ? Phase::Pause : Phase::Turn;
  pause_steps_ = 0;
  backed_m_ = 0;
  approached_m_ = 0;
  return advance(robot);
}

std::optional<BrainMotion> AdaptiveWalkSweep::shift_motion(const Eigen::Vector2d& way, double length_m, double& done_m) const {
  // An aimed shift brakes into its end (a corner's tip lies corner_margin_m from two edges, and the
  // formation's nodes lag the brain); other shifts keep the sampling speed.
  const double left = length_m - done_m;
  const double v = turn_.targeted ? std::min(speed_, std::max(kLeastShiftSpeed, std::sqrt(2 * kShiftBraking * left))) : speed_;
  if (v * period_s_ > left + 1e-9) return std::nullopt;
  done_m += v * period_s_;
  BrainMotion m;
  m.velocity = v * rotate(way, -pose_.yaw);
  return m;
}

BrainMotion AdaptiveWalkSweep::begin_leg(hal::Robot& robot) {
  leg_heading_ = turn_.heading;
  // A corner's tip visited is the whole leg: the line, within corner_margin_m of two edges, plans
  // its way out from there rather than fly a step on.
  if (turn_.targeted && turn_.leg_m <= 0) return start_leg_or_turn(robot, heading_vector(turn_.heading), std::nullopt);
  phase_ = Phase::Leg;
  return leg_motion();
}

BrainMotion AdaptiveWalkSweep::leg_motion() const {
  BrainMotion m;
  m.velocity = speed_ * rotate(heading_vector(leg_heading_), -pose_.yaw);
  return m;
}

BrainMotion AdaptiveWalkSweep::step(hal::Robot& robot) {
  period_s_ = robot.clock().period_s();
  if (!started_) leg_heading_ = robot.flight().state().yaw;
  started_ = true;
  remember(robot);
  return advance(robot);
}

BrainMotion AdaptiveWalkSweep::advance(hal::Robot& robot) {
  if (!planned_) {
    // A line that formed across an edge (a scattered start may leave it so) first turns to a leg
    // that brings it in; one formed inside sets off the way it faces.
    planned_ = true;
    const auto& known = edges_.edges();
    const bool across = std::any_of(known.begin(), known.end(), [&](const KnownEdge& e) { return line_clearance(e, pose_) < 0; });
    if (across) return start_leg_or_turn(robot, heading_vector(pose_.yaw), std::nullopt);
  }
  if (phase_ == Phase::Leg) {
    sampling_paused_ = false;
    // The leg follows its planned heading, not the yaw the turn ended at (within half a degree):
    // along an edge, that half degree would bring the line's end to it within a leg.
    const Eigen::Vector2d travel = heading_vector(leg_heading_);
    if (const auto met = edge_ahead(robot, travel)) return start_leg_or_turn(robot, travel, met);
    leg_m_ += speed_ * period_s_;
    return leg_motion();
  }
  // An edge first seen while the line backs off or turns (its ends swing over ground no camera has
  // seen) may stand in the planned path: plan again with it.
  if (p_.keep_inside && edges_.edges().size() != planned_edges_) {
    planned_edges_ = edges_.edges().size();
    const double step = speed_ * period_s_ + speed_ * speed_ / (2 * p_.max_accel_m_s2);
    const bool blocked =
        phase_ == Phase::BackOff    ? room_ahead(pose_, turn_.back) < std::min(step, turn_.backoff_m - backed_m_)
        : phase_ == Phase::Approach ? room_ahead(pose_, turn_.approach) < std::min(step, turn_.approach_m - approached_m_)
                                    : !keeps_inside(pose_, turn_.pivot, wrap_angle(turn_.yaw - pose_.yaw));
    if (blocked) {
      robot.log().debug("SoNS-ARW step {}: an edge first seen blocks the turn: planning again", robot.clock().step());
      return start_leg_or_turn(robot, heading_vector(leg_heading_), std::nullopt);
    }
  }
  if (phase_ == Phase::BackOff) {
    if (const auto m = shift_motion(turn_.back, turn_.backoff_m, backed_m_)) return *m;
    phase_ = turn_paused() ? Phase::Pause : Phase::Turn;
  }
  if (phase_ == Phase::Approach) {
    sampling_paused_ = false;
    if (const auto m = shift_motion(turn_.approach, turn_.approach_m, approached_m_)) return *m;
    return begin_leg(robot);
  }
  const double remaining = wrap_angle(turn_.yaw - robot.flight().state().yaw);
  if (std::abs(remaining) < kHeadingTolerance) {
    if (turn_.approach_m > 0) {
      phase_ = Phase::Approach;
      return advance(robot);
    }
    sampling_paused_ = false;
    return begin_leg(robot);
  }
  BrainMotion m;
  sampling_paused_ = turn_paused();
  m.sampling_paused = sampling_paused_;
  if (phase_ == Phase::Pause) {
    if (pause_steps_++ < p_.pause_lead_steps) return m;
    phase_ = Phase::Turn;
  }
  const double rate = p_.turn_tip_speed_m_s / far_radius(turn_.pivot);
  m.yaw_rate = std::clamp(remaining / robot.clock().period_s(), -rate, rate);
  m.velocity = m.yaw_rate * Eigen::Vector2d(turn_.pivot.y(), -turn_.pivot.x());
  return m;
}

}  // namespace swarmsweep::controllers
