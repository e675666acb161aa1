// Feeds the web page from a live run: the world's view topics (worldsim/server/view_publisher)
// turned into the page's JSON events as they arrive, in Fast DDS's receive thread.
#pragma once

#include "event_hub.hpp"
#include "swarmsweep/dds/dds_setup.hpp"

#include <memory>

namespace swarmsweep::monitor {

class LiveView {
 public:
  LiveView(dds::Participant& participant, EventHub& hub);
  ~LiveView();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmsweep::monitor
