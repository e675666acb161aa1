#pragma once

#include <cstdint>

namespace swarmsweep::hal {

// A small, fully specified generator (xoshiro256**, seeded through splitmix64), so that a stream
// gives the same numbers on every machine and standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed = 0);
  // The stream of `stream_id` within run `run_seed` (e.g. one per agent).
  static Random derive(std::uint64_t run_seed, std::uint64_t stream_id);

  std::uint64_t next();
  double uniform01();                  // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)
  bool bernoulli(double p);
  double normal(double mean, double sd);

 private:
  std::uint64_t s_[4];
};

}  // namespace swarmsweep::hal
