// Tells monitors how a real vehicle is doing (topic dds::topics::vehicle_state(id)): the session's
// phase, the autopilot's mode and arming, altitude, link health and the controller's hierarchy.
#pragma once

#include "swarmsweep/autopilot/session.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/protocol/step_data.hpp"

#include <optional>
#include <string>

namespace swarmsweep::vehicle {

class VehicleStatusPublisher {
 public:
  VehicleStatusPublisher(dds::Participant& participant, int agent_id, const autopilot::SessionOptions& session,
                         double rate_hz = 5);
  // Once per control loop; publishes at most rate_hz times a second.
  void update(const autopilot::Session& session, const protocol::Command* command, std::int64_t step,
              autopilot::SteadyClock::time_point now);

 private:
  dds::fdds::DataWriter* writer_ = nullptr;
  int id_;
  autopilot::AutopilotProfile profile_;
  autopilot::SteadyClock::duration period_;
  std::optional<autopilot::SteadyClock::time_point> last_;
  int parent_ = -1;
  bool sampling_ = false;
};

}  // namespace swarmsweep::vehicle
