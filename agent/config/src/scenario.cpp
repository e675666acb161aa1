#include "swarmsweep/config/scenario.hpp"

#include "swarmsweep/config/file_check.hpp"
#include "swarmsweep/config/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace swarmsweep::config {
namespace {

void read_positive(YamlSection& s, const std::string& key, double& value) {
  s.get(key, value);
  require_positive(s, key, value);
}

void read_non_negative(YamlSection& s, const std::string& key, double& value) {
  s.get(key, value);
  require_non_negative(s, key, value);
}

void read_polygon(YamlSection& s, WorldParams& w) {
  YAML::Node node = s.raw("polygon");
  if (!node || node.IsNull()) return;
  if (!node.IsSequence()) s.fail("polygon", "expected a list of [x, y] vertices");
  for (const auto& v : node) {
    if (!v.IsSequence() || v.size() != 2) s.fail("polygon", "every vertex must be [x, y]");
    try {
      w.arena_polygon.emplace_back(v[0].as<double>(), v[1].as<double>());
    } catch (const YAML::Exception&) {
      s.fail("polygon", "vertex coordinates must be numbers");
    }
    if (!std::isfinite(w.arena_polygon.back().first) || !std::isfinite(w.arena_polygon.back().second)) {
      s.fail("polygon", "vertex coordinates must be finite numbers");
    }
  }
  if (w.arena_polygon.empty()) return;  // [] = the square of size_m
  if (w.arena_polygon.size() < 3) s.fail("polygon", "needs at least 3 vertices");
  const auto n = w.arena_polygon.size();
  double turned = 0;  // a star's turns are all left too, but they add up to 4 pi or more
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = w.arena_polygon[i];
    const auto& b = w.arena_polygon[(i + 1) % n];
    const auto& c = w.arena_polygon[(i + 2) % n];
    const double cross = (b.first - a.first) * (c.second - b.second) - (b.second - a.second) * (c.first - b.first);
    const double dot = (b.first - a.first) * (c.first - b.first) + (b.second - a.second) * (c.second - b.second);
    if (cross <= 0) s.fail("polygon", "must be convex with vertices in counter-clockwise order");
    turned += std::atan2(cross, dot);
  }
  if (std::abs(turned - 2 * M_PI) > 1e-6) s.fail("polygon", "must be convex: its edges cross each other");
}

// `auto` (nullopt), true or false.
void read_auto_bool(YamlSection& s, const std::string& key, std::optional<bool>& value) {
  std::string text = value ? (*value ? "true" : "false") : "auto";
  s.get(key, text);
  if (text == "auto") value.reset();
  else if (text == "true") value = true;
  else if (text == "false") value = false;
  else s.fail(key, "expected auto, true or false, got '" + text + "'");
}

void read_choice(YamlSection& s, const std::string& key, std::string& value, const std::vector<std::string>& choices) {
  s.get(key, value);
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : " or ") + c;
    s.fail(key, "expected " + list + ", got '" + value + "'");
  }
}

std::size_t edge_count(const WorldParams& w) { return w.arena_polygon.empty() ? 4 : w.arena_polygon.size(); }

// An edge named by the way it faces, `longest`, or its index (WorldParams, StartArea).
void read_edge(YamlSection& s, std::string& edge, std::size_t edges) {
  s.get("edge", edge);
  for (const char* name : {"south", "north", "east", "west", "longest"}) {
    if (edge == name) return;
  }
  std::size_t used = 0;
  int index = -1;
  try {
    index = std::stoi(edge, &used);
  } catch (const std::exception&) {
  }
  if (used != edge.size() || edge.empty() || index < 0) {
    s.fail("edge", "expected south, north, east, west, longest or an edge's index, got '" + edge + "'");
  }
  if (static_cast<std::size_t>(index) >= edges) {
    s.fail("edge", "the arena has " + std::to_string(edges) + " edges (0 to " + std::to_string(edges - 1) + "), not " + edge);
  }
}

void read_world(YamlSection w, WorldParams& p) {
  auto arena = w.section("arena");
  read_positive(arena, "size_m", p.arena_size_m);
  read_polygon(arena, p);
  arena.finish();
  read_positive(w, "cell_m", p.cell_m);
  read_positive(w, "region_m", p.region_m);
  read_positive(w, "substep_s", p.substep_s);
  read_positive(w, "max_time_s", p.max_time_s);

  auto uav = w.section("uav");
  read_positive(uav, "max_speed_m_s", p.uav.max_speed_m_s);
  read_positive(uav, "max_accel_m_s2", p.uav.max_accel_m_s2);
  read_positive(uav, "max_climb_m_s", p.uav.max_climb_m_s);
  read_positive(uav, "max_yaw_rate_deg_s", p.uav.max_yaw_rate_deg_s);
  uav.finish();

  auto sampling = w.section("sampling");
  read_positive(sampling, "altitude_m", p.sampling.altitude_m);
  read_non_negative(sampling, "altitude_tolerance_m", p.sampling.altitude_tolerance_m);
  read_positive(sampling, "max_speed_m_s", p.sampling.max_speed_m_s);
  read_non_negative(sampling, "speed_tolerance", p.sampling.speed_tolerance);
  sampling.finish();

  auto camera = w.section("camera");
  camera.get("fov_deg", p.camera_fov_deg);
  require_range(camera, "fov_deg", p.camera_fov_deg, 1, 179);
  read_non_negative(camera, "noise_m", p.camera_noise_m);
  camera.finish();

  auto obstacles = w.section("obstacles");
  read_positive(obstacles, "range_m", p.obstacle_range_m);
  read_non_negative(obstacles, "altitude_band_m", p.obstacle_altitude_band_m);
  obstacles.finish();

  auto relpos = w.section("relative_positioning");
  read_positive(relpos, "range_m", p.relpos_range_m);
  read_non_negative(relpos, "noise_m", p.relpos_noise_m);
  relpos.finish();

  auto radio = w.section("radio");
  read_positive(radio, "max_range_m", p.radio_max_range_m);
  radio.get("loss_probability", p.radio_loss_probability);
  require_range(radio, "loss_probability", p.radio_loss_probability, 0, 1);
  read_auto_bool(radio, "sender_position", p.radio_sender_position);
  radio.finish();

  auto pheromone = w.section("pheromone");
  read_auto_bool(pheromone, "enabled", p.pheromone_enabled);
  read_non_negative(pheromone, "deposit_units", p.pheromone_deposit);
  read_non_negative(pheromone, "evaporation_units_per_paper_step", p.pheromone_evaporation_per_paper_step);
  read_positive(pheromone, "probe_distance_m", p.pheromone_probe_distance_m);
  pheromone.get("probe_angle_deg", p.pheromone_probe_angle_deg);
  require_range(pheromone, "probe_angle_deg", p.pheromone_probe_angle_deg, 0, 180);
  pheromone.finish();

  auto start = w.section("start");
  read_edge(start, p.start.edge, edge_count(p));
  start.get("offset", p.start.offset);
  require_range(start, "offset", p.start.offset, 0, 1);
  read_non_negative(start, "width_m", p.start.width_m);  // 0 and 0: a point
  read_non_negative(start, "depth_m", p.start.depth_m);
  read_non_negative(start, "inset_m", p.start.inset_m);
  read_positive(start, "altitude_m", p.start.altitude_m);
  read_non_negative(start, "min_spacing_m", p.start.min_spacing_m);
  start.get("heading_min_deg", p.start.heading_min_deg);
  start.get("heading_max_deg", p.start.heading_max_deg);
  if (p.start.heading_max_deg < p.start.heading_min_deg) {
    start.fail("heading_max_deg", "must not be less than heading_min_deg");
  }
  start.finish();

  auto sons = w.section("sons_start");
  std::string kind = p.sons_start.formed ? "formed" : "scattered";
  sons.get("kind", kind);
  if (kind != "formed" && kind != "scattered") sons.fail("kind", "expected formed or scattered, got '" + kind + "'");
  p.sons_start.formed = kind == "formed";
  read_edge(sons, p.sons_start.edge, edge_count(p));
  read_non_negative(sons, "inset_m", p.sons_start.inset_m);
  read_choice(sons, "rw_brain", p.sons_start.rw_brain, {"corner", "inside"});
  sons.get("rw_heading_min_deg", p.sons_start.rw_heading_min_deg);
  sons.get("rw_heading_max_deg", p.sons_start.rw_heading_max_deg);
  if (p.sons_start.rw_heading_max_deg < p.sons_start.rw_heading_min_deg) {
    sons.fail("rw_heading_max_deg", "must not be less than rw_heading_min_deg");
  }
  w.finish();
}

void read_lockstep(YamlSection l, LockstepParams& p) {
  l.get("domain", p.domain);
  require_range(l, "domain", p.domain, 0, 232);
  read_positive(l, "join_timeout_s", p.join_timeout_s);
  read_positive(l, "deadline_s", p.deadline_s);
  read_positive(l, "liveliness_lease_s", p.liveliness_lease_s);
  read_positive(l, "world_lease_s", p.world_lease_s);
  read_positive(l, "rejoin_after_s", p.rejoin_after_s);
  read_positive(l, "resend_s", p.resend_s);
  read_non_negative(l, "linger_s", p.linger_s);
  l.get("progress_every_steps", p.progress_every_steps);
  require_range(l, "progress_every_steps", p.progress_every_steps, 1, 1e9);
  l.get("free_running", p.free_running);
  read_non_negative(l, "view_hz", p.view_hz);
  read_non_negative(l, "view_heatmap_hz", p.view_heatmap_hz);
  read_choice(l, "transport", p.transport, {"dds", "local"});
  l.finish();
}


void read_vehicle(YamlSection v, VehicleParams& p) {
  read_choice(v, "autopilot", p.autopilot, {"px4", "ardupilot"});
  v.get("mavlink", p.mavlink);
  for (auto [key, value] : {std::pair{"takeoff_altitude_m", &p.takeoff_altitude_m}, {"max_speed_m_s", &p.max_speed_m_s},
                            {"max_climb_m_s", &p.max_climb_m_s}, {"max_yaw_rate_deg_s", &p.max_yaw_rate_deg_s},
                            {"altitude_gain", &p.altitude_gain}, {"max_altitude_m", &p.max_altitude_m},
                            {"heartbeat_timeout_s", &p.heartbeat_timeout_s}, {"telemetry_max_age_s", &p.telemetry_max_age_s},
                            {"command_timeout_s", &p.command_timeout_s}, {"perception_max_age_s", &p.perception_max_age_s},
                            {"connect_timeout_s", &p.connect_timeout_s}, {"ready_timeout_s", &p.ready_timeout_s},
                            {"mode_timeout_s", &p.mode_timeout_s}, {"arm_timeout_s", &p.arm_timeout_s},
                            {"takeoff_timeout_s", &p.takeoff_timeout_s}, {"land_timeout_s", &p.land_timeout_s},
                            {"land_command_timeout_s", &p.land_command_timeout_s},
                            {"land_mode_timeout_s", &p.land_mode_timeout_s},
                            {"land_descent_timeout_s", &p.land_descent_timeout_s},
                            {"max_accel_m_s2", &p.max_accel_m_s2}}) {
    read_positive(v, key, *value);
  }
  read_non_negative(v, "min_altitude_m", p.min_altitude_m);
  read_non_negative(v, "stream_before_mode_s", p.stream_before_mode_s);
  read_choice(v, "on_link_lost", p.on_link_lost, {"hover", "land"});
  read_choice(v, "on_stop", p.on_stop, {"land", "hover"});
  auto st = v.section("streams");
  auto& r = p.streams;
  for (auto [key, value] : {std::pair{"attitude_hz", &r.attitude_hz}, {"local_position_hz", &r.local_position_hz},
                            {"distance_sensor_hz", &r.distance_sensor_hz}, {"altitude_hz", &r.altitude_hz},
                            {"sys_status_hz", &r.sys_status_hz}, {"extended_sys_state_hz", &r.extended_sys_state_hz},
                            {"ekf_status_hz", &r.ekf_status_hz}}) {
    read_non_negative(st, key, *value);
    if (*value > 1000) st.fail(key, "must be at most 1000 Hz (0 = not asked for)");
  }
  st.finish();
  v.get("signing_key_file", p.signing_key_file);
  v.get("accept_unsigned", p.accept_unsigned);
  if (p.min_altitude_m >= p.max_altitude_m) v.fail("min_altitude_m", "must be below max_altitude_m");
  if (const double stages = p.land_command_timeout_s + p.land_mode_timeout_s + p.land_descent_timeout_s;
      stages > p.land_timeout_s) {
    std::ostringstream sum;
    sum << stages;
    v.fail("land_timeout_s", "must be at least land_command_timeout_s + land_mode_timeout_s + land_descent_timeout_s (" +
                                 sum.str() + " s)");
  }
  auto d = v.section("devices");
  for (auto [key, value] : {std::pair{"boundary_camera", &p.devices.boundary_camera}, {"obstacle_sensor", &p.devices.obstacle_sensor},
                            {"relative_positioning", &p.devices.relative_positioning}, {"radio", &p.devices.radio}}) {
    read_choice(d, key, *value, {"dds", "none"});
  }
  d.finish();
  v.finish();
}

void read_hil(YamlSection h, HilParams& p) {
  const YAML::Node list = h.raw("vehicles");
  if (list && !list.IsNull()) {
    if (!list.IsSequence()) h.fail("vehicles", "expected a list of {id, x, y, heading_deg}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      YamlSection v(list[i], h.key_path("vehicles") + "[" + std::to_string(i) + "]");
      HilVehicle vehicle;
      vehicle.id = -1;
      v.get("id", vehicle.id);
      if (vehicle.id < 0) v.fail("id", "is required (a non-negative agent id)");
      const int given = v.has("x") + v.has("y") + v.has("heading_deg");
      if (given != 0 && given != 3) v.fail("x", "give x, y and heading_deg together, or none (the simulator's start pose)");
      if (given == 3) {
        double x = 0, y = 0, heading = 0;
        v.get("x", x);
        v.get("y", y);
        v.get("heading_deg", heading);
        vehicle.x = x, vehicle.y = y, vehicle.heading_deg = heading;
      }
      v.finish();
      for (const auto& other : p.vehicles) {
        if (other.id == vehicle.id) v.fail("id", "agent " + std::to_string(vehicle.id) + " is listed twice");
      }
      p.vehicles.push_back(vehicle);
    }
  }
  read_non_negative(h, "leave_margin_m", p.leave_margin_m);
  read_positive(h, "telemetry_timeout_s", p.telemetry_timeout_s);
  read_positive(h, "perception_timeout_s", p.perception_timeout_s);
  h.finish();
}

void read_rb(YamlSection r, controllers::RbParams& p) {
  read_positive(r, "speed_m_s", p.speed_m_s);
  read_positive(r, "altitude_m", p.altitude_m);
  read_positive(r, "turn_rate_deg_s", p.turn_rate_deg_s);
  read_positive(r, "heading_tolerance_deg", p.heading_tolerance_deg);
  read_non_negative(r, "boundary_distance_m", p.boundary_distance_m);
  r.get("reverse_exclusion_deg", p.reverse_exclusion_deg);
  require_range(r, "reverse_exclusion_deg", p.reverse_exclusion_deg, 0, 89);
  read_positive(r, "short_range_m", p.short_range_m);
  r.get("short_cone_deg", p.short_cone_deg);
  require_range(r, "short_cone_deg", p.short_cone_deg, 0, 360);
  read_non_negative(r, "short_turn_min_deg", p.short_turn_min_deg);
  read_non_negative(r, "short_turn_max_deg", p.short_turn_max_deg);
  read_positive(r, "medium_range_m", p.medium_range_m);
  r.get("medium_cone_deg", p.medium_cone_deg);
  require_range(r, "medium_cone_deg", p.medium_cone_deg, 0, 360);
  read_non_negative(r, "medium_turn_min_deg", p.medium_turn_min_deg);
  read_non_negative(r, "medium_turn_max_deg", p.medium_turn_max_deg);
  if (p.short_turn_max_deg < p.short_turn_min_deg) r.fail("short_turn_max_deg", "must not be less than short_turn_min_deg");
  if (p.medium_turn_max_deg < p.medium_turn_min_deg) r.fail("medium_turn_max_deg", "must not be less than medium_turn_min_deg");
  r.finish();
}

void read_ldr(YamlSection r, controllers::LdrParams& p) {
  read_positive(r, "beacon_range_m", p.beacon_range_m);
  r.get("density_threshold", p.density_threshold);
  require_range(r, "density_threshold", p.density_threshold, 1, 1000);
  read_positive(r, "notify_range_m", p.notify_range_m);
  if (p.reaction == controllers::DensityReaction::Random) {
    read_non_negative(r, "turn_min_deg", p.turn_min_deg);
    read_non_negative(r, "turn_max_deg", p.turn_max_deg);
    if (p.turn_max_deg < p.turn_min_deg) r.fail("turn_max_deg", "must not be less than turn_min_deg");
  }
  const char* after_reaction = p.reaction == controllers::DensityReaction::Random
                                   ? "inhibit_after_notification_paper_steps"
                                   : "inhibit_after_rotation_paper_steps";
  read_non_negative(r, after_reaction, p.inhibit_after_notification_paper_steps);
  read_non_negative(r, "inhibit_after_obstacle_paper_steps", p.inhibit_after_obstacle_paper_steps);
  read_non_negative(r, "inhibit_after_boundary_paper_steps", p.inhibit_after_boundary_paper_steps);
  r.finish();
}

void read_pm(YamlSection r, controllers::PmParams& p) {
  read_positive(r, "turn_deg", p.turn_deg);
  read_non_negative(r, "inhibit_after_pheromone_paper_steps", p.inhibit_after_pheromone_paper_steps);
  read_non_negative(r, "inhibit_after_rb_reaction_paper_steps", p.inhibit_after_rb_reaction_paper_steps);
  r.finish();
}

void read_sons(YamlSection r, controllers::SonsParams& p) {
  r.get("brain_id", p.brain_id);
  require_range(r, "brain_id", p.brain_id, -1, 999);
  r.get("supervisors", p.formation.supervisors);
  if (p.formation.supervisors < 1 || p.formation.supervisors % 2 == 0) r.fail("supervisors", "must be odd and positive");
  r.get("sampling_per_supervisor", p.formation.sampling_per_supervisor);
  require_range(r, "sampling_per_supervisor", p.formation.sampling_per_supervisor, 0, 20);
  read_positive(r, "spacing_m", p.formation.spacing_m);
  read_positive(r, "supervisor_altitude_m", p.formation.supervisor_altitude_m);
  read_positive(r, "sampling_altitude_m", p.formation.sampling_altitude_m);
  read_positive(r, "speed_m_s", p.speed_m_s);
  read_non_negative(r, "sampling_speed_margin", p.sampling_speed_margin);
  read_positive(r, "max_speed_m_s", p.max_speed_m_s);
  read_positive(r, "position_gain", p.position_gain);
  read_positive(r, "yaw_gain", p.yaw_gain);
  read_positive(r, "max_yaw_rate_deg_s", p.max_yaw_rate_deg_s);
  r.get("parent_timeout_steps", p.parent_timeout_steps);
  require_range(r, "parent_timeout_steps", p.parent_timeout_steps, 1, 1e6);
  r.get("child_timeout_steps", p.child_timeout_steps);
  require_range(r, "child_timeout_steps", p.child_timeout_steps, 1, 1e6);
  read_non_negative(r, "start_timeout_s", p.start_timeout_s);
  read_positive(r, "settle_tolerance_m", p.settle_tolerance_m);
  r.get("independence_steps", p.independence_steps);
  require_range(r, "independence_steps", p.independence_steps, 0, 1e6);
  const int nodes = p.formation.supervisors * (1 + p.formation.sampling_per_supervisor);
  if (nodes > 127) r.fail("supervisors", "the formation may have at most 127 nodes");
  r.finish();
}

void read_sons_arw(YamlSection r, controllers::SonsArwParams& p) {
  r.get("keep_inside", p.keep_inside);
  read_non_negative(r, "inside_margin_m", p.inside_margin_m);
  r.get("pivot_turns", p.pivot_turns);
  read_positive(r, "turn_tip_speed_m_s", p.turn_tip_speed_m_s);
  r.get("pause_lead_steps", p.pause_lead_steps);
  require_range(r, "pause_lead_steps", p.pause_lead_steps, 0, 1000);
  r.get("sample_near_pivot", p.sample_near_pivot);
  r.get("edge_strips", p.edge_strips);
  r.get("fresh_heading", p.fresh_heading);
  r.get("heading_candidates", p.heading_candidates);
  require_range(r, "heading_candidates", p.heading_candidates, 1, 1000);
  r.get("reverse_exclusion_deg", p.reverse_exclusion_deg);
  require_range(r, "reverse_exclusion_deg", p.reverse_exclusion_deg, 0, 89);
  read_positive(r, "memory_cell_m", p.memory_cell_m);
  read_non_negative(r, "memory_horizon_s", p.memory_horizon_s);
  r.get("revisit_value", p.revisit_value);
  require_range(r, "revisit_value", p.revisit_value, 0, 1);
  r.get("observed_memory", p.observed_memory);
  r.get("restrip", p.restrip);
  r.get("shift_back", p.shift_back);
  r.get("crab_legs", p.crab_legs);
  r.get("crab_max_deg", p.crab_max_deg);
  require_range(r, "crab_max_deg", p.crab_max_deg, 0, 89);
  r.get("fresh_targets", p.fresh_targets);
  r.get("target_candidates", p.target_candidates);
  read_non_negative(r, "corner_margin_m", p.corner_margin_m);
  require_range(r, "target_candidates", p.target_candidates, 1, 100);
  read_positive(r, "lookahead_lines", p.lookahead_lines);
  read_non_negative(r, "min_leg_m", p.min_leg_m);
  read_non_negative(r, "overshoot_m", p.overshoot_m);
  r.get("edge_match_deg", p.edge_match_deg);
  require_range(r, "edge_match_deg", p.edge_match_deg, 0, 89);
  read_positive(r, "edge_match_m", p.edge_match_m);
  read_positive(r, "max_accel_m_s2", p.max_accel_m_s2);
  read_non_negative(r, "max_backoff_lines", p.max_backoff_lines);
  r.finish();
}

Scenario from_node(const YAML::Node& root) {
  Scenario s;
  YamlSection top(root, "");
  top.get("approach", s.approach);
  top.get("agents", s.agents);
  top.get("seed", s.seed);
  auto control = top.section("control");
  read_positive(control, "rate_hz", s.control_rate_hz);
  read_positive(control, "paper_step_s", s.controllers.paper_step_s);
  control.finish();
  read_world(top.section("world"), s.world);
  read_lockstep(top.section("lockstep"), s.lockstep);
  read_vehicle(top.section("vehicle"), s.vehicle);
  read_hil(top.section("hil"), s.hil);
  auto ctl = top.section("controllers");
  read_rb(ctl.section("rb"), s.controllers.rb);
  read_ldr(ctl.section("ldr_random"), s.controllers.ldr_random);
  read_ldr(ctl.section("ldr_repulsive"), s.controllers.ldr_repulsive);
  read_pm(ctl.section("pm"), s.controllers.pm);
  read_sons(ctl.section("sons"), s.controllers.sons);
  auto bs = ctl.section("sons_bs");
  bs.get("exit_margin_m", s.controllers.sons_bs.exit_margin_m);
  require_non_negative(bs, "exit_margin_m", s.controllers.sons_bs.exit_margin_m);
  bs.get("shift_left", s.controllers.sons_bs.shift_left);
  bs.finish();
  auto rw = ctl.section("sons_rw");
  read_non_negative(rw, "overshoot_m", s.controllers.sons_rw.overshoot_m);
  rw.get("reverse_exclusion_deg", s.controllers.sons_rw.reverse_exclusion_deg);
  require_range(rw, "reverse_exclusion_deg", s.controllers.sons_rw.reverse_exclusion_deg, 0, 89);
  read_positive(rw, "preparation_speed_m_s", s.controllers.sons_rw.preparation_speed_m_s);
  rw.finish();
  read_sons_arw(ctl.section("sons_arw"), s.controllers.sons_arw);
  ctl.finish();
  top.finish();
  validate(s);
  return s;
}

// The arena's bounding box.
struct Box {
  double x0, x1, y0, y1;
};

Box arena_box(const WorldParams& w) {
  if (w.arena_polygon.empty()) return {-w.arena_size_m / 2, w.arena_size_m / 2, -w.arena_size_m / 2, w.arena_size_m / 2};
  Box b{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (const auto& [x, y] : w.arena_polygon) {
    b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x), b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
  }
  return b;
}

// Sizes that would not fit in memory or time: refused here, naming the key, rather than failing
// later as an allocation error or a run that never ends.
void refuse_sizes_beyond_memory_or_time(const Scenario& s) {
  const auto amount = [](double v) {  // whole numbers as such, huge ones as 1.6e+15
    std::ostringstream text;
    if (v < 1e12) text << std::fixed << std::setprecision(0);
    else text << std::setprecision(2);
    text << v;
    return text.str();
  };
  const auto too_many = [&](const std::string& key, double count, const std::string& what, double limit) {
    if (count > limit) throw ConfigError("config: " + key + ": gives " + amount(count) + " " + what + ", more than " + amount(limit));
  };
  const auto box = arena_box(s.world);
  const double width = box.x1 - box.x0, height = box.y1 - box.y0;
  too_many("world.cell_m", std::ceil(width / s.world.cell_m) * std::ceil(height / s.world.cell_m),
           "coverage cells over an arena of " + amount(width) + " x " + amount(height) + " m", 1e8);
  if (s.world.region_m < s.world.cell_m) throw ConfigError("config: world.region_m: must not be less than world.cell_m");
  if (s.world.cell_m > std::min(width, height)) {
    throw ConfigError("config: world.cell_m: " + amount(s.world.cell_m) + " m is wider than the arena (" + amount(width) +
                      " x " + amount(height) + " m): one visit would cover it");
  }
  too_many("world.substep_s", s.period_s() / s.world.substep_s, "sub-steps per control step", 1e4);
  too_many("world.max_time_s", s.world.max_time_s / s.period_s(), "control steps", 1e9);
}

}  // namespace

void validate(const Scenario& s) {
  if (s.agents < 1 || s.agents > 10000) {
    throw ConfigError("config: agents: must be within [1, 10000], got " + std::to_string(s.agents));
  }
  const auto& known = controllers::available_approaches();
  if (std::find(known.begin(), known.end(), s.approach) == known.end()) {
    throw ConfigError("config: approach: unknown approach '" + s.approach +
                      "' (known: sons-bs, sons-rw, rb, ldr-random, ldr-repulsive, pm, sons-arw)");
  }
  for (const auto& v : s.hil.vehicles) {
    if (v.id >= s.agents) {
      throw ConfigError("config: hil.vehicles: agent " + std::to_string(v.id) + " is not below agents (" +
                        std::to_string(s.agents) + ")");
    }
  }
  if (s.world.substep_s > s.period_s()) {
    throw ConfigError("config: world.substep_s: must not exceed the control period (1/control.rate_hz)");
  }
  refuse_sizes_beyond_memory_or_time(s);
  if (s.approach.rfind("sons", 0) == 0 && s.controllers.sons.brain_id >= s.agents) {
    throw ConfigError("config: controllers.sons.brain_id: " + std::to_string(s.controllers.sons.brain_id) +
                      " is not below agents (" + std::to_string(s.agents) + ")");
  }
}

WorldParams resolved_world(const Scenario& s) {
  WorldParams w = s.world;
  if (!w.radio_sender_position) w.radio_sender_position = s.approach == "ldr-repulsive";
  if (!w.pheromone_enabled) w.pheromone_enabled = s.approach == "pm";
  w.pheromone_evaporation_per_s = w.pheromone_evaporation_per_paper_step / s.controllers.paper_step_s;
  return w;
}

Scenario parse_scenario(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("config: not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  return from_node(root);
}

Scenario load_scenario(const std::string& path) {
  if (path.empty()) return Scenario{};
  if (const std::string problem = regular_file_problem(path); !problem.empty()) throw ConfigError("config: " + problem);
  std::ifstream in(path);
  if (!in) throw ConfigError("config: cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return parse_scenario(text.str());
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

}  // namespace swarmsweep::config
