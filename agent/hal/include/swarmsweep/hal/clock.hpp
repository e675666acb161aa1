#pragma once

#include <cstdint>

namespace swarmsweep::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t step() const = 0;  // control steps since the start
  virtual double time_s() const = 0;
  virtual double period_s() const = 0;    // length of one control step
};

}  // namespace swarmsweep::hal
