#include "swarmsweep/world/world.hpp"

#include "swarmsweep/world/hil_frame.hpp"
#include "swarmsweep/world/sensors.hpp"

#include "swarmsweep/hal/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace swarmsweep::world {

Arena make_arena(const config::WorldParams& p) {
  if (p.arena_polygon.empty()) return Arena::square(p.arena_size_m);
  std::vector<Eigen::Vector2d> v;
  for (const auto& [x, y] : p.arena_polygon) v.emplace_back(x, y);
  return Arena(std::move(v));
}

namespace {
bool finite(const protocol::Command& c) {
  return std::isfinite(c.body_vx) && std::isfinite(c.body_vy) && std::isfinite(c.yaw_rate) &&
         std::isfinite(c.altitude);
}
// A new step's bundle: every field as in a fresh one, its lists emptied but their storage kept (no
// allocation per UAV per step). Copying a fresh bundle's empty lists clears them and keeps their
// storage; building the fresh bundle each time zeroed 216 bytes with `rep stos`, a sixth of RB's
// sensing. The inbox keeps its messages: it is swapped with the delivered one just after, and
// deliver() overwrites their storage in place.
void reset_keeping_capacity(protocol::SensorBundle& b) {
  static const protocol::SensorBundle kFresh{};
  auto inbox = std::move(b.inbox);
  b = kFresh;
  b.inbox = std::move(inbox);
}

// Stream id of the world's own noise, apart from every agent's stream (agents use their id).
constexpr std::uint64_t kWorldStream = 0xFFFF'FFFF'0000'0001ULL;
}  // namespace

World::World(const config::WorldParams& params, double period_s, std::vector<UavState> start, std::uint64_t seed)
    : p_(params),
      period_s_(period_s),
      substeps_(std::max(1, static_cast<int>(std::lround(period_s_ / p_.substep_s)))),
      step_limits_(p_.uav, period_s_ / substeps_),
      sampling_speed_(p_.sampling.max_speed_m_s * (1 + p_.sampling.speed_tolerance)),
      arena_(make_arena(params)),
      grid_(arena_, params.cell_m),
      pheromone_(grid_),
      pheromone_on_(params.pheromone_enabled.value_or(false)),
      radio_{params.radio_max_range_m, params.radio_loss_probability, params.radio_sender_position.value_or(false)},
      noise_(hal::Random::derive(seed, kWorldStream)),
      uavs_(std::move(start)),
      actuation_(uavs_.size()),
      headings_(uavs_.size()),
      sense_headings_(uavs_.size()),
      was_valid_(uavs_.size(), 0),
      cells_(uavs_.size()),
      real_(uavs_.size(), 0),
      measured_(uavs_.size()),
      from_(uavs_.size()),
      before_(uavs_.size()),
      outboxes_(uavs_.size()),
      inboxes_(uavs_.size()),
      bundles_(uavs_.size()),
      visits_(uavs_.size(), 0),
      near_(std::max(params.obstacle_range_m, 1.0)),
      camera_tan_half_fov_(tan_half_fov(params.camera_fov_deg)),
      last_neighbours_(uavs_.size()),
      mark_(uavs_.size(), 0) {
  for (std::size_t i = 0; i < uavs_.size(); ++i) actuation_[i].setpoint.altitude = uavs_[i].position.z();
  // A UAV that starts valid counts its current cell (sampling is off until its first command).
  near_.rebuild(uavs_);
  update_stats();
  sense();
}

std::size_t World::live_count() const {
  std::size_t n = 0;
  for (const auto& u : uavs_) n += u.alive;
  return n;
}

void World::remove_uav(std::size_t id) {
  if (id >= uavs_.size()) return;
  uavs_[id].alive = false;
  uavs_[id].velocity.setZero();
  outboxes_[id].clear();
}

void World::set_measured(std::size_t id, const UavState& measured) {
  if (id >= uavs_.size() || !uavs_[id].alive) return;
  real_[id] = 1;
  any_real_ = true;
  measured_[id] = measured;
  measured_[id].alive = true;
}

bool World::sampling_valid(std::size_t i) const {
  const auto& u = uavs_[i];
  const auto& rule = p_.sampling;
  return u.alive && actuation_[i].sampling &&
         std::abs(u.position.z() - rule.altitude_m) <= rule.altitude_tolerance_m + 1e-12 &&
         sampling_speed_.within(u.velocity.head<2>().squaredNorm());
}

void World::advance(const std::vector<const protocol::Command*>& commands) {
  for (std::size_t i = 0; i < uavs_.size(); ++i) {
    if (i >= commands.size() || !commands[i] || !uavs_[i].alive) {
      outboxes_[i].clear();
      continue;
    }
    const auto& c = *commands[i];
    if (finite(c)) {
      actuation_[i].setpoint = {c.body_vx, c.body_vy, c.yaw_rate, c.altitude};
    } else {
      actuation_[i].setpoint = {0, 0, 0, uavs_[i].position.z()};  // hover
    }
    actuation_[i].sampling = c.sampling;
    actuation_[i].parent = c.parent;
    outboxes_[i] = c.outbox;  // assigned over the last step's broadcasts, reusing their payloads' storage
  }
  counted_cells_.clear();
  if (any_real_) {
    for (std::size_t i = 0; i < uavs_.size(); ++i) from_[i] = uavs_[i].position;
  }
  for (int k = 0; k < substeps_; ++k) substep(step_limits_.dt, static_cast<double>(k + 1) / substeps_);
  if (pheromone_on_) pheromone_.evaporate(p_.pheromone_evaporation_per_s * period_s_);
  ++step_;
  near_.rebuild(uavs_);
  if (radio_.sender_position) {
    receiver_frames_.clear();
    for (std::size_t i = 0; i < uavs_.size(); ++i) receiver_frames_.push_back(sense_headings_[i].of(-uavs_[i].yaw));
  }
  deliver(outboxes_, uavs_, radio_, noise_, &near_, inboxes_, radio_.sender_position ? &receiver_frames_ : nullptr);
  update_stats();
  sense();
}

// In three passes over the UAVs, each in id order (so every sum and every first visit comes in
// the same order as one pass would give): a pass of independent UAVs lets the CPU overlap their
// square roots and divisions, where one long pass per UAV waited on each in turn.
void World::substep(double dt, double fraction) {
  const std::size_t n = uavs_.size();
  for (std::size_t i = 0; i < n; ++i) {
    auto& u = uavs_[i];
    if (!u.alive) continue;
    before_[i] = u.position.head<2>();
    if (real_[i]) {
      const auto& m = measured_[i];
      u.position = from_[i] + fraction * (m.position - from_[i]);
      u.velocity = m.velocity;
      u.yaw = m.yaw;
      u.yaw_rate = m.yaw_rate;
    } else {
      integrate(u, actuation_[i].setpoint, step_limits_, headings_[i]);
    }
  }
  // Summed in a local, in the same order: through the member, each sum waited on the last one's store.
  double flown = stats_.distance_flown_m;
  for (std::size_t i = 0; i < n; ++i) {
    if (!uavs_[i].alive) continue;
    const Eigen::Vector2d after = uavs_[i].position.head<2>();
    flown += (after - before_[i]).norm();
    if (!arena_.contains(after)) {
      stats_.outside_uav_s += dt;
      stats_.max_outside_m = std::max(stats_.max_outside_m, distance_outside(arena_, after));
    }
  }
  stats_.distance_flown_m = flown;
  for (std::size_t i = 0; i < n; ++i) {
    if (!uavs_[i].alive) continue;
    const bool valid = sampling_valid(i);
    if (valid) {
      const Eigen::Vector2d after = uavs_[i].position.head<2>();
      const CellIndex cell = grid_.cell_of(after);
      if (!was_valid_[i]) {
        if (grid_.visit(cell)) count_visit(cell, i);
      } else if (!(cells_[i] == cell)) {  // a sub-step mostly stays in its cell, entering none
        grid_.visit_path(before_[i], after, [this, i](const CellIndex& c) { count_visit(c, i); });
      }
      // Field by field: the cell is two 4-byte halves on the stack, and one 8-byte copy of them
      // waited for both stores to land (a failed store-to-load forwarding, a quarter of RB's sub-step).
      cells_[i].ix = cell.ix;
      cells_[i].iy = cell.iy;
    }
    was_valid_[i] = valid;
  }
}

void World::count_visit(const CellIndex& c, std::size_t uav) {
  counted_cells_.push_back(c.iy * grid_.nx() + c.ix);
  ++visits_[uav];
  if (pheromone_on_) pheromone_.deposit(c, p_.pheromone_deposit);
}

// Only pairs closer than the smallest separation so far can lower it, so the grid query's radius
// shrinks with it: the same minimum as over every pair.
void World::update_stats() {
  for (std::size_t i = 0; i < uavs_.size(); ++i) {
    if (!uavs_[i].alive) continue;
    near_.candidates(uavs_[i].position.head<2>(), stats_.min_separation_m, candidates_, false);
    for (const std::size_t j : candidates_) {
      if (j <= i || !uavs_[j].alive) continue;
      stats_.min_separation_m = std::min(stats_.min_separation_m, (uavs_[i].position - uavs_[j].position).norm());
    }
  }
}

// The candidates in a new order: those that were neighbours at the last step first, in that step's
// order (nearest first), then the others as the grid gave them. UAVs move little in a step, so the
// sensors' sort mostly finds its list in order already. What it returns does not depend on the
// order it is given (distance, then id: a total order).
void World::last_neighbours_first(std::size_t self) {
  if (++stamp_ == 0) {  // wrapped: no mark may equal a stamp still to come
    std::fill(mark_.begin(), mark_.end(), 0);
    stamp_ = 1;
  }
  for (const std::size_t j : candidates_) mark_[j] = stamp_;
  reordered_.clear();
  for (const std::uint32_t j : last_neighbours_[self]) {
    if (mark_[j] != stamp_) continue;
    reordered_.push_back(j);
    mark_[j] = 0;
  }
  for (const std::size_t j : candidates_) {
    if (mark_[j] == stamp_) reordered_.push_back(j);
  }
  candidates_.swap(reordered_);
}

void World::sense() {
  for (std::size_t i = 0; i < uavs_.size(); ++i) {
    auto& b = bundles_[i];
    const auto& u = uavs_[i];
    reset_keeping_capacity(b);
    b.agent_id = static_cast<std::int32_t>(i);
    b.step = step_;
    b.time_s = time_s();
    b.period_s = period_s_;
    b.sender_positions = radio_.sender_position;
    if (!u.alive) {
      b.inbox.clear();
      continue;
    }
    b.altitude = u.position.z();
    const hal::Rotation& to_me = sense_headings_[i].of(-u.yaw);
    const Eigen::Vector3d v = to_body(u.velocity, to_me);
    b.body_velocity = {v.x(), v.y(), v.z()};
    b.yaw = u.yaw;
    b.yaw_rate = u.yaw_rate;
    detect_boundaries_tan(arena_, u, camera_tan_half_fov_, b.edges);
    // Unsorted: obstacles and neighbours are ordered by distance, then id, whatever the input order.
    const double sensed_m = neighbours_on_ ? std::max(p_.obstacle_range_m, p_.relpos_range_m) : p_.obstacle_range_m;
    near_.candidates(u.position.head<2>(), sensed_m, candidates_, false);
    if (neighbours_on_) last_neighbours_first(i);
    detect_obstacles(uavs_, i, p_.obstacle_range_m, p_.obstacle_altitude_band_m, candidates_, to_me, b.obstacles);
    if (neighbours_on_) {
      observe_neighbours(uavs_, i, p_.relpos_range_m, candidates_, to_me, b.neighbours);
      auto& last = last_neighbours_[i];
      last.clear();
      for (const auto& n : b.neighbours) last.push_back(static_cast<std::uint32_t>(n.id));
    }
    b.inbox.swap(inboxes_[i]);  // deliver() overwrites the old messages in place next step
    if (pheromone_on_) {
      const auto probe = [&](double angle_deg) {
        const double a = u.yaw + hal::deg2rad(angle_deg);
        return pheromone_.level_at(u.position.head<2>() +
                                   p_.pheromone_probe_distance_m * Eigen::Vector2d(std::cos(a), std::sin(a)));
      };
      b.pheromone = {true, probe(0), probe(p_.pheromone_probe_angle_deg), probe(-p_.pheromone_probe_angle_deg)};
    }
    if (p_.camera_noise_m > 0) {
      for (auto& e : b.edges) e.distance += noise_.normal(0, p_.camera_noise_m);
    }
    if (p_.relpos_noise_m > 0) {
      for (auto& n : b.neighbours) {
        n.position.x += noise_.normal(0, p_.relpos_noise_m);
        n.position.y += noise_.normal(0, p_.relpos_noise_m);
        n.position.z += noise_.normal(0, p_.relpos_noise_m);
      }
    }
  }
}

}  // namespace swarmsweep::world
