#include "hil_bridge.hpp"

#include "swarmsweep/dds/convert.hpp"
#include "swarmsweep/world/sensors.hpp"
#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <spdlog/fmt/fmt.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <optional>

namespace swarmsweep::server {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {
// Several world steps' inboxes may pass between two of the agent's control steps.
fdds::DataWriterQos queued_writer_qos(int depth) {
  auto qos = dds::stream_writer_qos();
  qos.history().depth = depth;
  return qos;
}
fdds::DataReaderQos queued_reader_qos(int depth) {
  auto qos = dds::stream_reader_qos();
  qos.history().depth = depth;
  return qos;
}
const char* hold_text(int hold) {
  switch (hold) {
    case msg::HOLD_LEFT_ARENA: return "left the arena";
    case msg::HOLD_NO_PERCEPTION: return "lost the world's perception";
    default: return "hovering";
  }
}
}  // namespace

struct HilBridge::Impl {
  struct Vehicle {
    int id = 0;
    world::ArenaPose start;
    fdds::DataReader* telemetry = nullptr;
    fdds::DataReader* radio = nullptr;
    fdds::DataWriter *boundary = nullptr, *obstacles = nullptr, *neighbours = nullptr, *inbox = nullptr,
                     *pheromone = nullptr;
    msg::VehicleTelemetry latest{};
    bool have = false;
    Clock::time_point received{};
    std::optional<world::HilFrame> frame;
    double frame_origin[3] = {NAN, NAN, NAN};
    std::deque<protocol::Broadcast> pending;  // radio frames not yet put into a world step
    double used_stamp = 0;
    bool gone = false;
    // For the report.
    std::int64_t samples = 0;
    double max_gap_s = 0;
    double max_link_age_s = 0;
    double max_outside_m = 0;
    std::int64_t visits = 0;
    // Steps in which it sensed another UAV, and in which a simulated UAV sensed it.
    std::int64_t senses_obstacle = 0, senses_neighbour = 0, sensed_as_obstacle = 0, sensed_as_neighbour = 0;
    std::string left_reason;
    std::int64_t left_step = -1;
  };

  Impl(dds::Participant& p, const config::Scenario& s, std::shared_ptr<spdlog::logger> l)
      : scenario(s), log(std::move(l)), timeout_s(s.hil.telemetry_timeout_s) {
    for (const auto& hv : s.hil.vehicles) {
      Vehicle v;
      v.id = hv.id;
      v.start = world::hil_start_pose(s, hv.id);
      v.telemetry = p.reader(p.topic<msg::VehicleTelemetryPubSubType>(dds::topics::telemetry(hv.id)), queued_reader_qos(8));
      v.radio = p.reader(p.topic<msg::RadioFramePubSubType>(dds::topics::radio(hv.id)), queued_reader_qos(64));
      const auto one = dds::stream_writer_qos();
      v.boundary = p.writer(p.topic<msg::BoundaryPerceptionPubSubType>(dds::topics::perception(hv.id, "boundary")), one);
      v.obstacles = p.writer(p.topic<msg::ObstaclePerceptionPubSubType>(dds::topics::perception(hv.id, "obstacles")), one);
      v.neighbours = p.writer(p.topic<msg::NeighbourPerceptionPubSubType>(dds::topics::perception(hv.id, "neighbours")), one);
      v.inbox = p.writer(p.topic<msg::RadioInboxPubSubType>(dds::topics::perception(hv.id, "radio")), queued_writer_qos(8));
      v.pheromone = p.writer(p.topic<msg::PheromonePerceptionPubSubType>(dds::topics::perception(hv.id, "pheromone")), one);
      log->info("agent {} is a real vehicle: it starts at ({:.2f}, {:.2f}) m facing {:.1f} deg in the arena", hv.id,
                v.start.x, v.start.y, v.start.heading * 180 / M_PI);
      vehicles.push_back(std::move(v));
    }
  }

  Vehicle* find(int id) {
    for (auto& v : vehicles) {
      if (v.id == id) return &v;
    }
    return nullptr;
  }

  void poll(Vehicle& v) {
    msg::VehicleTelemetry t;
    fdds::SampleInfo info;
    while (v.telemetry->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || t.agent_id() != v.id) continue;
      if (v.have && t.stamp_s() < v.latest.stamp_s()) continue;
      const auto now = Clock::now();
      if (v.have) v.max_gap_s = std::max(v.max_gap_s, std::chrono::duration<double>(now - v.received).count());
      v.latest = t;
      v.have = true;
      v.received = now;
      ++v.samples;
      v.max_link_age_s = std::max(v.max_link_age_s, t.link_age_s());
      v.max_outside_m = std::max(v.max_outside_m, t.outside_m());
    }
    msg::RadioFrame f;
    while (v.radio->take_next_sample(&f, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || f.sender() != v.id) continue;
      protocol::Broadcast b;
      b.range = f.range();
      const auto n = std::min<std::size_t>(f.length(), protocol::kRadioPayload);
      b.payload.assign(f.payload().begin(), f.payload().begin() + static_cast<std::ptrdiff_t>(n));
      v.pending.push_back(std::move(b));
    }
  }

  void leave(Vehicle& v, world::CoverageRun& run, const std::string& reason) {
    v.gone = true;
    v.left_reason = reason;
    v.left_step = run.world().step();
    log->warn("real vehicle {} leaves the run at step {}: {}", v.id, v.left_step, reason);
    run.fail_agent(v.id, reason);
  }

  // Does a simulated UAV see real vehicle `v` among its obstacles, or its neighbours?
  void count_sensing(Vehicle& v, const world::World& w) {
    const auto& me = w.uavs()[static_cast<std::size_t>(v.id)];
    const auto& mine = w.bundle(static_cast<std::size_t>(v.id));
    v.senses_obstacle += !mine.obstacles.empty();
    v.senses_neighbour += !mine.neighbours.empty();
    bool as_obstacle = false, as_neighbour = false;
    for (std::size_t j = 0; j < w.size(); ++j) {
      if (w.is_real(j) || !w.uavs()[j].alive) continue;
      const auto& b = w.bundle(j);
      for (const auto& n : b.neighbours) as_neighbour = as_neighbour || n.id == v.id;
      const Eigen::Vector3d rel = world::to_body(me.position - w.uavs()[j].position, w.uavs()[j].yaw);
      for (const auto& o : b.obstacles) {
        as_obstacle = as_obstacle || (Eigen::Vector3d(o.x, o.y, o.z) - rel).norm() < 1e-6;
      }
    }
    v.sensed_as_obstacle += as_obstacle;
    v.sensed_as_neighbour += as_neighbour;
  }

  // The telemetry's pose in the arena frame.
  world::UavState measured(Vehicle& v) {
    const auto& t = v.latest;
    const double origin[3] = {t.origin_ned().x(), t.origin_ned().y(), t.origin_yaw()};
    if (!v.frame || origin[0] != v.frame_origin[0] || origin[1] != v.frame_origin[1] || origin[2] != v.frame_origin[2]) {
      v.frame.emplace(v.start, world::LocalPose{origin[0], origin[1], origin[2]});
      std::copy(origin, origin + 3, v.frame_origin);
    }
    world::UavState s;
    const auto xy = v.frame->position(t.position_ned().x(), t.position_ned().y());
    const double z = std::isfinite(t.altitude()) ? t.altitude() : t.origin_ned().z() - t.position_ned().z();
    s.position = {xy.x(), xy.y(), z};
    const auto vxy = v.frame->velocity(t.velocity_ned().x(), t.velocity_ned().y());
    s.velocity = {vxy.x(), vxy.y(), -t.velocity_ned().z()};
    s.yaw = v.frame->heading(t.yaw());
    s.yaw_rate = -t.yaw_rate();
    return s;
  }

  config::Scenario scenario;
  std::shared_ptr<spdlog::logger> log;
  double timeout_s;
  std::vector<Vehicle> vehicles;
  dds::PerceptionSamples samples;
  std::vector<double> ages;
};

HilBridge::HilBridge(dds::Participant& participant, const config::Scenario& scenario, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(participant, scenario, std::move(log))) {}

HilBridge::~HilBridge() = default;

bool HilBridge::real(int id) const { return impl_->find(id) != nullptr; }

bool HilBridge::joined(int id) {
  auto* v = impl_->find(id);
  if (!v) return false;
  impl_->poll(*v);
  v->pending.clear();  // broadcasts from before the run are not part of it
  return v->have && v->latest.flying() && v->latest.origin_valid() &&
         std::chrono::duration<double>(Clock::now() - v->received).count() <= impl_->timeout_s;
}

void HilBridge::before_advance(world::CoverageRun& run, std::vector<protocol::Command>& commands,
                               std::vector<const protocol::Command*>& pointers) {
  auto& m = *impl_;
  for (auto& v : m.vehicles) {
    if (v.gone) continue;
    const auto i = static_cast<std::size_t>(v.id);
    if (!run.world().uavs()[i].alive) {
      v.gone = true;
      continue;
    }
    m.poll(v);
    const double silent = v.have ? std::chrono::duration<double>(Clock::now() - v.received).count() : 1e9;
    if (silent > m.timeout_s) {
      m.leave(v, run, fmt::format("telemetry lost for {:.1f} s (hil.telemetry_timeout_s {})", silent, m.timeout_s));
      continue;
    }
    const auto& t = v.latest;
    if (t.hold() != msg::HOLD_NONE) {
      m.leave(v, run, fmt::format("its agent made it hover: {} (by {:.2f} m, hil.leave_margin_m {})", hold_text(t.hold()),
                                  t.outside_m(), m.scenario.hil.leave_margin_m));
      continue;
    }
    if (!t.flying()) {
      m.leave(v, run, "its controller is no longer in command (landing, link lost or a pilot took over)");
      continue;
    }
    run.world().set_measured(i, m.measured(v));
    v.used_stamp = t.stamp_s();
    auto& c = commands[i];
    c = protocol::Command{};
    c.agent_id = v.id;
    c.step = run.world().step();
    c.sampling = t.sampling();
    c.parent = t.parent();
    while (!v.pending.empty() && c.outbox.size() < protocol::kMaxOutbox) {
      c.outbox.push_back(std::move(v.pending.front()));
      v.pending.pop_front();
    }
    pointers[i] = &c;
  }
}

void HilBridge::after_advance(const world::World& world) {
  auto& m = *impl_;
  for (auto& v : m.vehicles) {
    if (v.gone || !world.uavs()[static_cast<std::size_t>(v.id)].alive) continue;
    const auto& bundle = world.bundle(static_cast<std::size_t>(v.id));
    v.visits = world.visits_of(static_cast<std::size_t>(v.id));
    m.count_sensing(v, world);
    dds::to_perception(bundle, v.used_stamp, m.samples);
    v.boundary->write(&m.samples.boundary);
    v.obstacles->write(&m.samples.obstacles);
    v.neighbours->write(&m.samples.neighbours);
    v.inbox->write(&m.samples.radio);
    if (bundle.pheromone.available) v.pheromone->write(&m.samples.pheromone);
  }
}

const std::vector<double>& HilBridge::link_ages() {
  auto& m = *impl_;
  m.ages.assign(static_cast<std::size_t>(m.scenario.agents), NAN);
  const auto now = Clock::now();
  for (const auto& v : m.vehicles) {
    if (v.have) m.ages[static_cast<std::size_t>(v.id)] = std::chrono::duration<double>(now - v.received).count();
  }
  return m.ages;
}

nlohmann::json HilBridge::report() const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& v : impl_->vehicles) {
    nlohmann::json j{{"id", v.id},
                     {"start", {{"x", v.start.x}, {"y", v.start.y}, {"heading_deg", v.start.heading * 180 / M_PI}}},
                     {"telemetry_samples", v.samples},
                     {"max_telemetry_gap_s", v.max_gap_s},
                     {"max_heartbeat_age_s", v.max_link_age_s},
                     {"max_outside_m", v.max_outside_m},
                     {"cell_visits", v.visits},
                     {"steps_sensing_obstacles", v.senses_obstacle},
                     {"steps_sensing_neighbours", v.senses_neighbour},
                     {"steps_sensed_as_obstacle", v.sensed_as_obstacle},
                     {"steps_sensed_as_neighbour", v.sensed_as_neighbour}};
    if (!v.left_reason.empty()) j["left"] = {{"step", v.left_step}, {"reason", v.left_reason}};
    out.push_back(std::move(j));
  }
  return {{"vehicles", out}};
}

}  // namespace swarmsweep::server
