#include "swarmsweep/sim/sim_robot.hpp"

#include <stdexcept>

namespace swarmsweep::sim {
namespace {

Eigen::Vector3d eig(const protocol::Vec3& v) { return {v.x, v.y, v.z}; }

class Flight : public hal::FlightController {
 public:
  void set_body_velocity(const Eigen::Vector2d& v, double yaw_rate) override {
    cmd.body_vx = v.x();
    cmd.body_vy = v.y();
    cmd.yaw_rate = yaw_rate;
  }
  void set_target_altitude(double altitude) override { cmd.altitude = altitude; }
  hal::FlightState state() const override { return state_; }
  void load(const protocol::SensorBundle& b) {
    state_.altitude = b.altitude;
    state_.body_velocity = eig(b.body_velocity);
    state_.yaw = b.yaw;
    state_.yaw_rate = b.yaw_rate;
  }
  protocol::Command cmd;

 private:
  hal::FlightState state_;
};

class Payload : public hal::SamplingPayload {
 public:
  void set_active(bool a) override { active_ = a; }
  bool active() const override { return active_; }

 private:
  bool active_ = false;
};

class Clock : public hal::Clock {
 public:
  std::int64_t step() const override { return step_; }
  double time_s() const override { return time_s_; }
  double period_s() const override { return period_s_; }
  void load(const protocol::SensorBundle& b) {
    step_ = b.step;
    time_s_ = b.time_s;
    period_s_ = b.period_s;
  }

 private:
  std::int64_t step_ = 0;
  double time_s_ = 0, period_s_ = 0.1;
};

class Camera : public hal::BoundaryCamera {
 public:
  const std::vector<hal::BoundaryDetection>& detections() const override { return detections_; }
  void load(const protocol::SensorBundle& b) {
    detections_.clear();
    for (const auto& e : b.edges) detections_.push_back({e.distance, {e.normal_x, e.normal_y}});
  }

 private:
  std::vector<hal::BoundaryDetection> detections_;
};

class Obstacles : public hal::ObstacleSensor {
 public:
  const std::vector<Eigen::Vector3d>& obstacles() const override { return obstacles_; }
  void load(const protocol::SensorBundle& b) {
    obstacles_.clear();
    for (const auto& o : b.obstacles) obstacles_.push_back(eig(o));
  }

 private:
  std::vector<Eigen::Vector3d> obstacles_;
};

class Positioning : public hal::RelativePositioning {
 public:
  const std::vector<hal::NeighbourPose>& neighbours() const override { return neighbours_; }
  void load(const protocol::SensorBundle& b) {
    neighbours_.clear();
    for (const auto& n : b.neighbours) neighbours_.push_back({n.id, eig(n.position), n.yaw});
  }

 private:
  std::vector<hal::NeighbourPose> neighbours_;
};

class Radio : public hal::Radio {
 public:
  void broadcast(const hal::Payload& payload, double range_m) override {
    if (payload.size() > protocol::kRadioPayload) {
      throw std::length_error("radio payload of " + std::to_string(payload.size()) + " bytes exceeds " +
                              std::to_string(protocol::kRadioPayload));
    }
    if (sent >= protocol::kMaxOutbox) {
      throw std::length_error("more than " + std::to_string(protocol::kMaxOutbox) + " broadcasts in one step");
    }
    // In place over the last step's broadcasts, keeping their payloads' storage.
    if (sent == outbox.size()) outbox.emplace_back();
    outbox[sent].range = range_m;
    outbox[sent].payload.assign(payload.begin(), payload.end());
    ++sent;
  }
  const std::vector<hal::RadioMessage>& received() const override { return received_; }
  bool reports_sender_position() const override { return sender_positions_; }
  std::size_t max_payload_bytes() const override { return protocol::kRadioPayload; }
  // Element by element, so that each message's payload reuses the storage of the last step's
  // (copied), or trades storage with the bundle's (taken).
  template <bool kTake, class Bundle>
  void load(Bundle& b) {
    sent = 0;
    sender_positions_ = b.sender_positions;
    received_.resize(b.inbox.size());
    for (std::size_t i = 0; i < b.inbox.size(); ++i) {
      auto& m = b.inbox[i];
      auto& r = received_[i];
      r.sender = m.sender;
      if constexpr (kTake) r.payload.swap(m.payload);
      else r.payload.assign(m.payload.begin(), m.payload.end());
      r.sender_position = m.has_position ? std::optional<Eigen::Vector3d>(eig(m.position)) : std::nullopt;
    }
  }
  std::vector<protocol::Broadcast> outbox;  // the first `sent` are this step's
  std::size_t sent = 0;

 private:
  std::vector<hal::RadioMessage> received_;
  bool sender_positions_ = false;
};

class Pheromone : public hal::PheromoneSensor {
 public:
  hal::PheromoneReading read() const override { return reading_; }
  void load(const protocol::SensorBundle& b) { reading_ = {b.pheromone.ahead, b.pheromone.left, b.pheromone.right}; }

 private:
  hal::PheromoneReading reading_;
};

}  // namespace

struct SimRobot::Devices {
  Flight flight;
  Payload payload;
  Clock clock;
  Camera camera;
  Obstacles obstacles;
  Positioning positioning;
  Radio radio;
  Pheromone pheromone;
  bool pheromone_available = false;
};

SimRobot::SimRobot(int id, std::uint64_t run_seed, std::shared_ptr<spdlog::logger> logger, DeviceSet devices,
                   std::string backend)
    : id_(id),
      offered_(devices),
      backend_(std::move(backend)),
      random_(hal::Random::derive(run_seed, static_cast<std::uint64_t>(id))),
      logger_(std::move(logger)),
      devices_(std::make_unique<Devices>()) {
  devices_->flight.cmd.agent_id = id;
}

SimRobot::~SimRobot() = default;

void SimRobot::load(const protocol::SensorBundle& b) {
  load_devices(b);
  devices_->radio.load<false>(b);
}

void SimRobot::consume(protocol::SensorBundle& b) {
  load_devices(b);
  devices_->radio.load<true>(b);
}

void SimRobot::load_devices(const protocol::SensorBundle& b) {
  auto& d = *devices_;
  d.flight.load(b);
  d.clock.load(b);
  d.camera.load(b);
  d.obstacles.load(b);
  d.positioning.load(b);
  d.pheromone.load(b);
  d.pheromone_available = b.pheromone.available;
}

protocol::Command SimRobot::command() const {
  protocol::Command c;
  command(c);
  return c;
}

void SimRobot::command(protocol::Command& c) const {
  auto outbox = std::move(c.outbox);  // kept, so that its payloads' storage is reused
  c = devices_->flight.cmd;
  c.step = devices_->clock.step();
  c.sampling = devices_->payload.active();
  const auto& radio = devices_->radio;
  outbox.assign(radio.outbox.begin(), radio.outbox.begin() + static_cast<std::ptrdiff_t>(radio.sent));
  c.outbox = std::move(outbox);
}

hal::FlightController& SimRobot::flight() { return devices_->flight; }
hal::SamplingPayload& SimRobot::payload() { return devices_->payload; }
const hal::Clock& SimRobot::clock() const { return devices_->clock; }
void SimRobot::ask(bool DeviceSet::*device, const char* name) const {
  if (asked_.*device) return;
  if (sealed_) throw std::logic_error(std::string("the controller asked for the ") + name + " after init()");
  asked_.*device = true;
}

const hal::BoundaryCamera* SimRobot::boundary_camera() const {
  ask(&DeviceSet::boundary_camera, "boundary camera");
  return offered_.boundary_camera ? &devices_->camera : nullptr;
}
const hal::ObstacleSensor* SimRobot::obstacle_sensor() const {
  ask(&DeviceSet::obstacle_sensor, "obstacle sensor");
  return offered_.obstacle_sensor ? &devices_->obstacles : nullptr;
}
const hal::RelativePositioning* SimRobot::relative_positioning() const {
  ask(&DeviceSet::relative_positioning, "relative-positioning sensor");
  return offered_.relative_positioning ? &devices_->positioning : nullptr;
}
hal::Radio* SimRobot::radio() {
  ask(&DeviceSet::radio, "radio");
  return offered_.radio ? &devices_->radio : nullptr;
}
const hal::PheromoneSensor* SimRobot::pheromone_sensor() const {
  return devices_->pheromone_available ? &devices_->pheromone : nullptr;
}

}  // namespace swarmsweep::sim
