#pragma once

namespace swarmsweep::hal {

// Virtual pheromone levels 1 m ahead and 45 deg to either side (PM; simulation only).
struct PheromoneReading {
  double ahead = 0;
  double left = 0;
  double right = 0;
};

class PheromoneSensor {
 public:
  virtual ~PheromoneSensor() = default;
  virtual PheromoneReading read() const = 0;
};

}  // namespace swarmsweep::hal
