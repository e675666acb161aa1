#include "vehicle_status.hpp"

#include "perception_link.hpp"
#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/publisher/DataWriter.hpp>

#include <cmath>
#include <limits>

namespace swarmsweep::vehicle {

VehicleStatusPublisher::VehicleStatusPublisher(dds::Participant& p, int agent_id, const autopilot::SessionOptions& session,
                                               double rate_hz)
    : id_(agent_id), profile_(session.profile),
      period_(std::chrono::duration_cast<autopilot::SteadyClock::duration>(std::chrono::duration<double>(1.0 / rate_hz))) {
  writer_ = p.writer(p.topic<msg::VehicleStatePubSubType>(dds::topics::vehicle_state(agent_id)), dds::stream_writer_qos());
}

void VehicleStatusPublisher::update(const autopilot::Session& session, const protocol::Command* command,
                                    std::int64_t step, autopilot::SteadyClock::time_point now) {
  if (command) {
    parent_ = command->parent;
    sampling_ = command->sampling;
  }
  if (last_ && now - *last_ < period_) return;
  last_ = now;
  const auto& t = session.telemetry();
  msg::VehicleState s;
  s.stamp_s(wall_clock_s());
  s.agent_id(id_);
  s.step(step);
  s.phase(autopilot::to_string(session.phase()));
  s.autopilot(profile_.name);
  s.custom_mode(t.heartbeat.message.custom_mode);
  s.in_control_mode(t.heartbeat.at && profile_.in_control_mode(t.heartbeat.message.custom_mode));
  s.armed(t.armed());
  s.sampling(session.controller_may_run() && sampling_);
  s.altitude(session.altitude(now));
  s.heartbeat_age_s(t.heartbeat.at ? std::chrono::duration<double>(now - *t.heartbeat.at).count() : -1.0);
  s.parent(session.controller_may_run() ? parent_ : -1);
  writer_->write(&s);
}

}  // namespace swarmsweep::vehicle
