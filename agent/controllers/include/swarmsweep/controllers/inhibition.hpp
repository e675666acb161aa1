#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace swarmsweep::controllers {

// A behaviour switched off for a number of control steps after a reaction. The paper starts the
// window when the reaction's rotation is over: schedule() at the reaction, settle() at the first
// step with no turn in progress (step k); the behaviour is then off during steps k .. k+n-1 and on
// again from step k+n. A shorter window never cuts a longer one short.
class Inhibition {
 public:
  void schedule(std::int64_t steps) { pending_ = std::max(pending_, steps); }
  void settle(std::int64_t now) {
    if (pending_ > 0) until_ = std::max(until_, now - 1 + pending_);
    pending_ = 0;
  }
  bool active(std::int64_t now) const { return pending_ == 0 && now > until_; }

 private:
  std::int64_t until_ = std::numeric_limits<std::int64_t>::min() / 2;
  std::int64_t pending_ = 0;
};

// The paper counts in ARGoS steps (SPEC section 7): their length in control steps, rounded up so
// that a window is never shorter than the paper's.
inline std::int64_t control_steps(double paper_steps, double paper_step_s, double period_s) {
  return static_cast<std::int64_t>(std::ceil(paper_steps * paper_step_s / period_s - 1e-9));
}

}  // namespace swarmsweep::controllers
