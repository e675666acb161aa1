// Feeds the web page from real vehicles (agent --backend mavlink): there are no world positions,
// so it shows what each agent reports on dds::topics::vehicle_state(id): session phase, autopilot
// mode and arming, altitude, link health and the SoNS hierarchy, plus how long each has been silent.
#pragma once

#include "event_hub.hpp"
#include "swarmsweep/dds/dds_setup.hpp"

#include <atomic>
#include <memory>

namespace swarmsweep::monitor {

class VehicleView {
 public:
  VehicleView(dds::Participant& participant, EventHub& hub, int agents);
  ~VehicleView();
  // Republishes the table once a second (so that silence shows) until stop.
  void run(const std::atomic<bool>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmsweep::monitor
