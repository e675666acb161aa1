#pragma once

namespace swarmsweep::hal {

// The sampling camera: on a real vehicle it triggers and logs captures while active.
class SamplingPayload {
 public:
  virtual ~SamplingPayload() = default;
  virtual void set_active(bool active) = 0;
  virtual bool active() const = 0;
};

}  // namespace swarmsweep::hal
