// What a controller may touch: the devices of one UAV. Backends implement what they can; a
// device a backend lacks is nullptr, and require() turns that into a clear start-up error.
#pragma once

#include "swarmsweep/hal/boundary_camera.hpp"
#include "swarmsweep/hal/clock.hpp"
#include "swarmsweep/hal/flight_controller.hpp"
#include "swarmsweep/hal/obstacle_sensor.hpp"
#include "swarmsweep/hal/pheromone_sensor.hpp"
#include "swarmsweep/hal/radio.hpp"
#include "swarmsweep/hal/random.hpp"
#include "swarmsweep/hal/relative_positioning.hpp"
#include "swarmsweep/hal/sampling_payload.hpp"

#include <spdlog/logger.h>

#include <stdexcept>
#include <string>

namespace swarmsweep::hal {

class MissingDevice : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Robot {
 public:
  virtual ~Robot() = default;
  virtual int id() const = 0;
  virtual std::string backend() const = 0;

  virtual FlightController& flight() = 0;
  virtual SamplingPayload& payload() = 0;
  virtual const Clock& clock() const = 0;
  virtual Random& random() = 0;
  virtual spdlog::logger& log() = 0;

  virtual const BoundaryCamera* boundary_camera() const { return nullptr; }
  virtual const ObstacleSensor* obstacle_sensor() const { return nullptr; }
  virtual const RelativePositioning* relative_positioning() const { return nullptr; }
  virtual Radio* radio() { return nullptr; }
  virtual const PheromoneSensor* pheromone_sensor() const { return nullptr; }

  template <class Device>
  Device& require(Device* device, const std::string& device_name, const std::string& needed_by) {
    if (!device) {
      throw MissingDevice("backend '" + backend() + "' has no " + device_name + ", which " +
                          needed_by + " needs");
    }
    return *device;
  }
};

}  // namespace swarmsweep::hal
