// The simulated world: ground truth for every UAV, stepped one control period at a time.
// Plain C++ in and out (protocol::Command in, protocol::SensorBundle out): no transport in here.
#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/hal/random.hpp"
#include "swarmsweep/protocol/step_data.hpp"
#include "swarmsweep/world/arena.hpp"
#include "swarmsweep/world/coverage_grid.hpp"
#include "swarmsweep/world/norm_bound.hpp"
#include "swarmsweep/world/pheromone_field.hpp"
#include "swarmsweep/world/radio_medium.hpp"
#include "swarmsweep/world/spatial_grid.hpp"
#include "swarmsweep/world/uav_model.hpp"

#include <cstdint>
#include <vector>

namespace swarmsweep::world {

Arena make_arena(const config::WorldParams& p);

struct FlightStats {
  double min_separation_m = 1e9;  // smallest distance between two live UAVs at any control step
  double outside_uav_s = 0;       // UAV-seconds spent outside the arena
  double max_outside_m = 0;       // the farthest any UAV went outside the arena (beyond an edge's line)
  double distance_flown_m = 0;    // horizontal path length, all UAVs
};

class World {
 public:
  // `params` as resolved by config::resolved_world (no `auto` left).
  World(const config::WorldParams& params, double period_s, std::vector<UavState> start, std::uint64_t seed);

  std::size_t size() const { return uavs_.size(); }
  std::int64_t step() const { return step_; }
  double time_s() const { return static_cast<double>(step_) * period_s_; }
  double period_s() const { return period_s_; }
  // What UAV `id` senses at the current step.
  const protocol::SensorBundle& bundle(std::size_t id) const { return bundles_[id]; }
  // The same for an agent that takes its inbox's payloads (sim::SimAgent::step_consuming): nothing
  // reads a bundle after its agent's step, and sense() fills every bundle afresh each step.
  protocol::SensorBundle& bundle_to_consume(std::size_t id) { return bundles_[id]; }

  // Integrates one control period. commands[i] == nullptr: UAV i gets no new command this step
  // (it keeps its previous setpoint). Then senses for the next step.
  void advance(const std::vector<const protocol::Command*>& commands);
  // The UAV crashed (its agent failed): it leaves the world.
  void remove_uav(std::size_t id);
  // Hardware in the loop: UAV `id` is a real vehicle, and this is where its telemetry puts it
  // (arena frame). advance() does not integrate it: it moves it here in a straight line over the
  // period, and counts its cells by the sampling rule like any other. Its command still gives its
  // sampling flag, broadcasts and parent; its setpoint is ignored.
  void set_measured(std::size_t id, const UavState& measured);
  bool is_real(std::size_t id) const { return real_[id] != 0; }

  // Relative positioning off: bundles from the next step on carry no neighbours, unless the
  // scenario adds noise to them (then they are still drawn, to keep the world's noise stream).
  // For controllers that never asked for that sensor; the costliest one in a crowded swarm.
  void set_relative_positioning(bool on) { neighbours_on_ = on || p_.relpos_noise_m > 0; }

  const std::vector<UavState>& uavs() const { return uavs_; }
  const Arena& arena() const { return arena_; }
  const CoverageGrid& coverage() const { return grid_; }
  const PheromoneField& pheromone() const { return pheromone_; }
  const FlightStats& stats() const { return stats_; }
  std::size_t live_count() const;
  // What the last advance() did, for recording and viewing: the cells it counted (row-major grid
  // indices, in order), and each UAV's sampling flag, broadcasts and reported SoNS parent.
  const std::vector<int>& counted_cells() const { return counted_cells_; }
  bool sampling(std::size_t id) const { return actuation_[id].sampling; }
  const std::vector<protocol::Broadcast>& broadcasts(std::size_t id) const { return outboxes_[id]; }
  int parent(std::size_t id) const { return actuation_[id].parent; }
  // Cell visits counted for UAV `id` since the start.
  std::int64_t visits_of(std::size_t id) const { return visits_[id]; }

 private:
  struct Actuation {
    UavSetpoint setpoint;
    bool sampling = false;
    int parent = -1;
  };
  void substep(double dt, double fraction);
  void count_visit(const CellIndex& c, std::size_t uav);
  void sense();
  void update_stats();
  bool sampling_valid(std::size_t i) const;

  config::WorldParams p_;
  double period_s_;
  int substeps_;            // per control step
  StepLimits step_limits_;  // of one sub-step
  NormBound sampling_speed_;
  Arena arena_;
  CoverageGrid grid_;
  PheromoneField pheromone_;
  bool pheromone_on_;
  bool neighbours_on_ = true;
  RadioSettings radio_;
  hal::Random noise_;
  std::vector<UavState> uavs_;
  std::vector<Actuation> actuation_;
  std::vector<HeadingCache> headings_;        // integration: body to world
  std::vector<HeadingCache> sense_headings_;  // sensing and radio: world to body (the rotation by -yaw)
  std::vector<hal::Rotation> receiver_frames_;  // this step's sense_headings_, for the radio
  std::vector<std::uint8_t> was_valid_;
  std::vector<CellIndex> cells_;  // where each UAV was at its last valid sub-step: was_valid_ means its cell now
  std::vector<std::uint8_t> real_;
  bool any_real_ = false;
  std::vector<UavState> measured_;       // real vehicles: where the step ends
  std::vector<Eigen::Vector3d> from_;    // real vehicles: where the step began
  std::vector<Eigen::Vector2d> before_;  // where each UAV began the sub-step
  std::vector<std::vector<protocol::Broadcast>> outboxes_;
  std::vector<std::vector<protocol::ReceivedMessage>> inboxes_;
  std::vector<protocol::SensorBundle> bundles_;
  FlightStats stats_;
  std::vector<int> counted_cells_;
  std::vector<std::int64_t> visits_;
  std::int64_t step_ = 0;
  SpatialGrid near_;                     // the UAVs' positions now, for every range query; cells of the
                                         // obstacle range, the query every UAV makes every step
  double camera_tan_half_fov_;
  std::vector<std::size_t> candidates_;  // scratch for near_ queries
  // Each UAV's neighbours of the last step, nearest first, so that sensing sorts a nearly sorted list.
  std::vector<std::vector<std::uint32_t>> last_neighbours_;
  std::vector<std::uint32_t> mark_;       // scratch of last_neighbours_first: stamp_ = a candidate not yet listed
  std::uint32_t stamp_ = 0;
  std::vector<std::size_t> reordered_;    // scratch of last_neighbours_first

  void last_neighbours_first(std::size_t self);
};

}  // namespace swarmsweep::world
