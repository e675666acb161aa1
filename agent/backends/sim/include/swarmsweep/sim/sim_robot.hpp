// The HAL backed by the simulator: devices read one step's SensorBundle and write one Command.
#pragma once

#include "swarmsweep/hal/robot.hpp"
#include "swarmsweep/protocol/step_data.hpp"

#include <memory>

namespace swarmsweep::sim {

// The devices a bundle-fed robot offers (the real backend may lack some; the simulator has all).
struct DeviceSet {
  bool boundary_camera = true, obstacle_sensor = true, relative_positioning = true, radio = true;
};

class SimRobot : public hal::Robot {
 public:
  SimRobot(int id, std::uint64_t run_seed, std::shared_ptr<spdlog::logger> logger, DeviceSet devices = {},
           std::string backend = "sim");
  ~SimRobot() override;

  // Starts a step: the devices now show this bundle and the outbox is empty.
  void load(const protocol::SensorBundle& bundle);
  // The same, taking the inbox's payloads instead of copying them: `bundle`'s messages are left
  // holding earlier payloads' storage, for whoever fills the bundle next.
  void consume(protocol::SensorBundle& bundle);
  // Ends a step: the setpoints in force and the broadcasts made during it.
  protocol::Command command() const;
  // The same into `out`, keeping its outbox's storage.
  void command(protocol::Command& out) const;

  int id() const override { return id_; }
  std::string backend() const override { return backend_; }
  hal::FlightController& flight() override;
  hal::SamplingPayload& payload() override;
  const hal::Clock& clock() const override;
  hal::Random& random() override { return random_; }
  spdlog::logger& log() override { return *logger_; }
  const hal::BoundaryCamera* boundary_camera() const override;
  const hal::ObstacleSensor* obstacle_sensor() const override;
  const hal::RelativePositioning* relative_positioning() const override;
  hal::Radio* radio() override;
  const hal::PheromoneSensor* pheromone_sensor() const override;

  // The devices the controller has asked for so far (their accessors called).
  const DeviceSet& asked() const { return asked_; }
  // From now on, asking for a device not asked for before throws std::logic_error: the simulator
  // may leave the sensors nobody asked for at start-up unsimulated, so a controller must require()
  // its devices in init(), never first in step().
  void seal() { sealed_ = true; }

 private:
  void load_devices(const protocol::SensorBundle& bundle);  // every device but the radio
  void ask(bool DeviceSet::*device, const char* name) const;
  struct Devices;
  int id_;
  DeviceSet offered_;
  std::string backend_;
  hal::Random random_;
  std::shared_ptr<spdlog::logger> logger_;
  std::unique_ptr<Devices> devices_;
  mutable DeviceSet asked_{false, false, false, false};
  bool sealed_ = false;
};

}  // namespace swarmsweep::sim
