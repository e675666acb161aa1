// The scenario: every number of the experiment, with the paper's setup as defaults.
#pragma once

#include "swarmsweep/config/config_error.hpp"
#include "swarmsweep/controllers/controller_factory.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swarmsweep::config {

struct UavLimits {
  double max_speed_m_s = 3.0;
  double max_accel_m_s2 = 2.0;
  double max_climb_m_s = 1.0;
  double max_yaw_rate_deg_s = 90;
};

struct SamplingRule {
  double altitude_m = 1.5;
  double altitude_tolerance_m = 0.1;
  double max_speed_m_s = 1.0;
  double speed_tolerance = 0.01;  // fraction of max_speed_m_s
};

// Starts are placed relative to the arena, never in absolute coordinates: the arena is unknown to
// the UAVs, and a start written for one arena would lie outside another. An edge is named by the
// way it faces (south = the edge whose outward normal points most nearly to -y), `longest`, or its
// index (0 = from the polygon's first vertex to its second; the square's are south, east, north, west).
// Its frame: `along` runs from its first vertex to its second (counter-clockwise), `in` points inside.

// The decentralised methods' start: a strip along an edge, uniform over its part inside the arena.
struct StartArea {
  std::string edge = "south";
  double offset = 0.5;   // the strip's centre along the edge, as a fraction of it from its first vertex
  double width_m = 20;   // along the edge
  double depth_m = 3;    // inward
  double inset_m = 0;    // between the edge and the strip
  double altitude_m = 1.5;
  double min_spacing_m = 1.5;
  double heading_min_deg = 0, heading_max_deg = 180;  // from the edge's `along` direction, ccw (90 = straight in)
};

// Where the SoNS methods start (SPEC section 6): `formed` = spawned in formation along an edge (the
// paper's start); `scattered` = the decentralised start strip above, to self-organise.
//  - SoNS-BS and sons-arw: the line along the edge, facing straight in, every node inset_m inside
//    every edge, as far along the edge as it goes towards the end it does not shift to (the
//    paper's brain at (10, -19.5) in its square);
//  - SoNS-RW: the brain at the corner where the edge ends, heading rw_heading_*_deg from the edge's
//    direction, as far as they point into the arena there. rw_brain: corner = the brain at the corner itself, half the line outside (the
//    paper's start, the only formed start not checked for being inside); inside = moved in along
//    the corner's bisector until every node is inset_m inside (a heading at which it cannot be is
//    drawn again).
struct SonsStart {
  bool formed = true;
  std::string edge = "south";
  double inset_m = 0.5;  // the centre of the edge's cell row
  std::string rw_brain = "corner";  // corner | inside
  double rw_heading_min_deg = 90, rw_heading_max_deg = 180;
};

struct WorldParams {
  double arena_size_m = 40;
  std::vector<std::pair<double, double>> arena_polygon;  // convex, ccw; empty = square of arena_size_m
  double cell_m = 1.0;
  double region_m = 10.0;  // LCU regions
  double substep_s = 0.01;
  double max_time_s = 3000;
  UavLimits uav;
  SamplingRule sampling;
  double camera_fov_deg = 90;
  double camera_noise_m = 0;
  double obstacle_range_m = 2.5;
  double obstacle_altitude_band_m = 0.5;
  double relpos_range_m = 10;
  double relpos_noise_m = 0;
  double radio_max_range_m = 10;
  double radio_loss_probability = 0;
  std::optional<bool> radio_sender_position;  // nullopt = auto: on for LDR-Repulsive
  std::optional<bool> pheromone_enabled;      // nullopt = auto: on for PM
  double pheromone_deposit = 5000;            // units per cell visit
  double pheromone_evaporation_per_paper_step = 1;
  double pheromone_evaporation_per_s = 0;  // derived by resolved_world from the line above
  double pheromone_probe_distance_m = 1.0;  // cells read ahead, left and right
  double pheromone_probe_angle_deg = 45;
  StartArea start;
  SonsStart sons_start;
};

struct LockstepParams {
  int domain = 0;
  double join_timeout_s = 60;
  double deadline_s = 5.0;   // wall-clock time an agent may take to answer one step
  double liveliness_lease_s = 4;  // an agent's DDS liveliness lease (lost = failed)
  double rejoin_after_s = 20;  // no world matched both ways this long: the agent joins again
  double world_lease_s = 3;  // the world's DDS participant lease: agents and monitors leave when it lapses
  double resend_s = 0.05;    // re-send a step to an agent that has not answered after this
  double linger_s = 10;      // keep the result available for a late monitor this long
  int progress_every_steps = 50;
  bool free_running = false;  // step on the wall clock instead of waiting for every agent
  double view_hz = 20;          // live view (monitor --http): UAV states per wall-clock second; 0 = off
  double view_heatmap_hz = 2;   // and coverage heatmaps
  // How steps travel: "dds" always, or "local": agents on the world's machine (and network
  // namespace) over a Unix socket, the others over DDS. Discovery, status and results stay on DDS.
  std::string transport = "dds";
};

// Where each device of a real vehicle comes from: "dds" (a perception process or the companion
// computers' network) or "none" (the vehicle has no such device).
struct VehicleDevices {
  std::string boundary_camera = "dds";
  std::string obstacle_sensor = "dds";
  std::string relative_positioning = "dds";
  std::string radio = "dds";
};

// The real backend: agent --backend mavlink flies a PX4 or ArduPilot vehicle.
// Telemetry rates asked of the autopilot (MAV_CMD_SET_MESSAGE_INTERVAL); 0 = not asked for.
struct VehicleStreams {
  double attitude_hz = 50;
  double local_position_hz = 30;
  double distance_sensor_hz = 10;
  double altitude_hz = 10;
  double sys_status_hz = 2;
  double extended_sys_state_hz = 5;
  double ekf_status_hz = 2;  // ArduPilot's EKF_STATUS_REPORT
};

struct VehicleParams {
  std::string autopilot = "px4";       // px4 | ardupilot
  std::string mavlink = "udp://:14540";
  double takeoff_altitude_m = 1.5;
  double max_speed_m_s = 1.5;
  double max_climb_m_s = 0.5;
  double max_yaw_rate_deg_s = 90;
  double altitude_gain = 1.0;
  double min_altitude_m = 0.5;
  double max_altitude_m = 10;
  double heartbeat_timeout_s = 1.5;
  double telemetry_max_age_s = 0.5;
  double stream_before_mode_s = 1.0;
  double command_timeout_s = 1.0;      // a refused or unanswered command is resent after this
  double connect_timeout_s = 60;
  double ready_timeout_s = 120;
  double mode_timeout_s = 30;
  double arm_timeout_s = 30;
  double takeoff_timeout_s = 30;
  // The landing's ways down (README "Stopping and giving up", docs/SAFETY.md): each stage's limit;
  // their sum must not exceed land_timeout_s, the whole landing's.
  double land_command_timeout_s = 5;
  double land_mode_timeout_s = 5;
  double land_descent_timeout_s = 40;
  double land_timeout_s = 60;
  double max_accel_m_s2 = 1.0;
  std::string on_link_lost = "hover";  // hover | land
  std::string on_stop = "land";        // land | hover
  VehicleStreams streams;
  std::string signing_key_file;        // 64 hex digits or a passphrase; empty = unsigned
  bool accept_unsigned = false;        // with a key: also take unsigned frames
  double perception_max_age_s = 0.5;   // older perception counts as nothing seen
  VehicleDevices devices;
};

// Hardware in the loop (README "Hardware in the loop"): agents flown by real autopilots inside the
// world simulator's virtual arena, next to simulated UAVs.
struct HilVehicle {
  int id = 0;
  // Where the vehicle stands in the arena frame when it arms (its autopilot's local frame at that
  // moment maps onto this pose). nullopt = the pose the simulator gives agent `id` at the start.
  std::optional<double> x, y, heading_deg;
  bool has_pose() const { return x.has_value(); }
};

struct HilParams {
  std::vector<HilVehicle> vehicles;  // empty = no real vehicle (an ordinary run)
  double leave_margin_m = 1.5;       // a real vehicle this far outside the arena is made to hover
  double telemetry_timeout_s = 2.0;  // world: a real vehicle silent this long leaves the run
  double perception_timeout_s = 1.0; // agent: no perception from the world this long: hover
  const HilVehicle* vehicle(int id) const {
    for (const auto& v : vehicles) {
      if (v.id == id) return &v;
    }
    return nullptr;
  }
  bool real(int id) const { return vehicle(id) != nullptr; }
};

struct Scenario {
  std::string approach = "rb";
  int agents = 25;
  std::uint64_t seed = 1;
  double control_rate_hz = 10;
  WorldParams world;
  LockstepParams lockstep;
  VehicleParams vehicle;
  HilParams hil;
  controllers::ControllerParams controllers;

  double period_s() const { return 1.0 / control_rate_hz; }
  // A run with real vehicles always steps on the wall clock: their autopilots do.
  bool free_running() const { return lockstep.free_running || !hil.vehicles.empty(); }
};

// The world parameters with every `auto` resolved for the scenario's approach.
WorldParams resolved_world(const Scenario& s);

// Loads a scenario file; an empty path gives the defaults. Throws ConfigError (one line, naming
// the key) for unreadable files, unknown keys, wrong types and out-of-range values.
Scenario load_scenario(const std::string& path);
Scenario parse_scenario(const std::string& yaml_text);
// Checks the cross-field rules (called by the loaders; call again after command-line overrides).
void validate(const Scenario& s);

}  // namespace swarmsweep::config
