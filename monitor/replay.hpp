// Plays a finished run's recording to the web page: play/pause, speed and seeking by step, with
// the heatmap rebuilt from the recorded cell counts, so the page shows exactly the run's coverage.
#pragma once

#include "event_hub.hpp"
#include "swarmsweep/record/recording.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <mutex>

namespace swarmsweep::monitor {

class Replay {
 public:
  Replay(record::Recording recording, nlohmann::json metrics, EventHub& hub, double speed);
  // A control from the page, as JSON: {"play": bool}, {"speed": x}, {"seek": step}; answers the
  // replay's status. Throws std::invalid_argument on a bad control.
  std::string control(const std::string& body);
  // Plays until stop, publishing at `hz`.
  void run(const std::atomic<bool>& stop, double hz = 20);

 private:
  void show_locked(bool heatmap_due);
  std::string status_locked() const;

  record::Recording rec_;
  nlohmann::json metrics_;
  EventHub& hub_;
  std::mutex mutex_;
  double position_ = 0;  // frame index, fractional while playing slowly
  std::size_t shown_ = 0;
  bool shown_any_ = false;
  bool playing_ = true;
  double speed_;
  std::vector<std::int32_t> visits_;  // cumulative up to shown_
  std::size_t counted_up_to_ = 0;     // frames [0, counted_up_to_) are in visits_
};

}  // namespace swarmsweep::monitor
