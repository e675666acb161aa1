// A scripted HAL for controller tests: set what the sensors show, run a step, read the setpoints.
#pragma once

#include "swarmsweep/hal/robot.hpp"

#include <spdlog/sinks/null_sink.h>

#include <memory>

namespace swarmsweep::testing {

class FakeRobot : public hal::Robot, hal::FlightController, hal::SamplingPayload, hal::Clock,
                  hal::BoundaryCamera, hal::ObstacleSensor, hal::RelativePositioning, hal::Radio {
 public:
  explicit FakeRobot(std::uint64_t seed = 1)
      : random_(seed), logger_(std::make_shared<spdlog::logger>("fake", std::make_shared<spdlog::sinks::null_sink_mt>())) {}

  // What the sensors show.
  hal::FlightState flight_state;
  std::vector<hal::BoundaryDetection> edges;
  std::vector<Eigen::Vector3d> obstacle_list;
  std::vector<hal::NeighbourPose> neighbour_list;
  std::vector<hal::RadioMessage> inbox;
  std::int64_t step_index = 0;
  double period = 0.1;
  bool has_obstacle_sensor = true;

  // What the controller commanded.
  Eigen::Vector2d velocity_cmd{0, 0};
  double yaw_rate_cmd = 0;
  double altitude_cmd = 0;
  bool sampling = false;
  std::vector<std::pair<hal::Payload, double>> sent;

  // Applies the commanded yaw rate for one period, as the simulator's yaw model does.
  void advance_yaw() {
    flight_state.yaw += yaw_rate_cmd * period;
    ++step_index;
  }

  int id() const override { return 0; }
  std::string backend() const override { return "fake"; }
  hal::FlightController& flight() override { return *this; }
  hal::SamplingPayload& payload() override { return *this; }
  const hal::Clock& clock() const override { return *this; }
  hal::Random& random() override { return random_; }
  spdlog::logger& log() override { return *logger_; }
  const hal::BoundaryCamera* boundary_camera() const override { return this; }
  const hal::ObstacleSensor* obstacle_sensor() const override { return has_obstacle_sensor ? this : nullptr; }
  const hal::RelativePositioning* relative_positioning() const override { return this; }
  hal::Radio* radio() override { return this; }

  void set_body_velocity(const Eigen::Vector2d& v, double rate) override {
    velocity_cmd = v;
    yaw_rate_cmd = rate;
  }
  void set_target_altitude(double a) override { altitude_cmd = a; }
  hal::FlightState state() const override { return flight_state; }
  void set_active(bool a) override { sampling = a; }
  bool active() const override { return sampling; }
  std::int64_t step() const override { return step_index; }
  double time_s() const override { return static_cast<double>(step_index) * period; }
  double period_s() const override { return period; }
  const std::vector<hal::BoundaryDetection>& detections() const override { return edges; }
  const std::vector<Eigen::Vector3d>& obstacles() const override { return obstacle_list; }
  const std::vector<hal::NeighbourPose>& neighbours() const override { return neighbour_list; }
  void broadcast(const hal::Payload& p, double range) override { sent.emplace_back(p, range); }
  const std::vector<hal::RadioMessage>& received() const override { return inbox; }
  bool reports_sender_position() const override { return false; }
  std::size_t max_payload_bytes() const override { return 48; }

 private:
  hal::Random random_;
  std::shared_ptr<spdlog::logger> logger_;
};

}  // namespace swarmsweep::testing
