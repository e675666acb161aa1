// The world's live view for monitors (monitor --http): the recording header once, then UAV
// states and coverage heatmaps decimated on the wall clock. Broadcasts between two views are
// merged into the next one so that a ring is never missed. Never an input to the run.
#pragma once

#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/record/recording.hpp"
#include "swarmsweep/world/world.hpp"

#include <chrono>
#include <memory>

namespace swarmsweep::server {

class ViewPublisher {
 public:
  ViewPublisher(dds::Participant& participant, const record::Header& header, double state_hz, double heatmap_hz);
  ~ViewPublisher();
  // After every world step (in the lockstep's thread): cheap unless a view is due. `link_age_s`:
  // per UAV, a real vehicle's telemetry age (NaN for a simulated one), or null without any.
  void on_step(const world::World& world, double steps_per_s, bool final_step,
               const std::vector<double>* link_age_s = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmsweep::server
