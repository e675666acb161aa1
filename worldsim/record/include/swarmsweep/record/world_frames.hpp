// Frames and headers of a recording taken from the world model: what the recorder stores each
// step and what the world simulator shows the live monitor.
#pragma once

#include "swarmsweep/record/recording.hpp"
#include "swarmsweep/world/world.hpp"

namespace swarmsweep::record {

Header header_of(const world::World& world, const std::string& approach, std::uint64_t seed);
// The world's state after its last advance.
Frame frame_of(const world::World& world);
// The same into `frame`, reusing its storage.
void fill_frame(const world::World& world, Frame& frame);

// Records a coverage run step by step (hook it to CoverageRun::on_step).
class Recorder {
 public:
  Recorder(const world::World& world, const std::string& approach, std::uint64_t seed)
      : encoder_(header_of(world, approach, seed)) {}
  void add(const world::World& world) {
    fill_frame(world, frame_);
    encoder_.add(frame_);
  }
  std::vector<std::uint8_t> finish() const { return encoder_.finish(); }

 private:
  Encoder encoder_;
  Frame frame_;  // kept between steps: no allocation per step
};

}  // namespace swarmsweep::record
