// A recorded run for the recording and replay tests: the world stepped with fixed commands that
// make its UAVs fly, sample, broadcast (now and then) and report a hierarchy.
#pragma once

#include "swarmsweep/config/scenario.hpp"
#include "swarmsweep/record/world_frames.hpp"
#include "swarmsweep/world/coverage_run.hpp"

namespace swarmsweep::testing_support {

// A short run on the default arena, with constant commands that make the UAVs fly, broadcast and sample.
struct RecordedRun {
  record::Recording expected;
  std::vector<std::uint8_t> bytes;
  double covered_fraction = 0;
};

inline RecordedRun short_run(int steps) {
  config::Scenario s;
  s.approach = "rb";
  s.agents = 4;
  world::CoverageRun run(s);
  record::Recorder recorder(run.world(), s.approach, s.seed);
  RecordedRun out;
  out.expected.header = record::header_of(run.world(), s.approach, s.seed);
  out.expected.frames.push_back(record::frame_of(run.world()));
  recorder.add(run.world());
  run.on_step = [&](const world::World& w) {
    recorder.add(w);
    out.expected.frames.push_back(record::frame_of(w));
  };
  std::vector<protocol::Command> commands(4);
  std::vector<const protocol::Command*> pointers;
  for (int i = 0; i < 4; ++i) {
    commands[i].agent_id = i;
    commands[i].body_vx = 0.3 + 0.2 * i;
    commands[i].yaw_rate = 0.2 * (i - 1.5);
    commands[i].altitude = 1.5;
    commands[i].sampling = true;
    commands[i].parent = i - 1;
    if (i % 2) commands[i].outbox.push_back({10.0, {1, 2, 3}});
    pointers.push_back(&commands[i]);
  }
  // Odd UAVs fall silent every third step: a frame after a broadcast must not keep its range.
  for (int k = 0; k < steps && !run.finished(); ++k) {
    for (int i = 1; i < 4; i += 2) {
      commands[i].outbox.clear();
      if (k % 3 != 1) commands[i].outbox.push_back({10.0, {1, 2, 3}});
    }
    run.advance(pointers);
  }
  out.bytes = recorder.finish();
  out.covered_fraction = run.world().coverage().covered_fraction();
  return out;
}

}  // namespace swarmsweep::testing_support
