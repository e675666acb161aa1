#include "hil_link.hpp"

#include "perception_link.hpp"
#include "swarmsweep/dds/convert.hpp"
#include "swarmsweep/world/coverage_run.hpp"
#include "swarmsweep/world/hil_frame.hpp"
#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <cmath>
#include <optional>

namespace swarmsweep::vehicle {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using autopilot::SteadyClock;

namespace {
double seconds(SteadyClock::duration d) { return std::chrono::duration<double>(d).count(); }
}  // namespace

struct HilLink::Impl {
  Impl(dds::Participant& p, const config::Scenario& s, int agent_id, std::shared_ptr<spdlog::logger> l)
      : id(agent_id),
        log(std::move(l)),
        hil(s.hil),
        telemetry_max_age_s(s.vehicle.telemetry_max_age_s),
        sender_positions(config::resolved_world(s).radio_sender_position.value_or(false)),
        arena(world::make_arena(config::resolved_world(s))), start(world::hil_start_pose(s, agent_id)) {
    telemetry = p.writer(p.topic<msg::VehicleTelemetryPubSubType>(dds::topics::telemetry(id)), dds::stream_writer_qos());
    auto queued = dds::stream_reader_qos();
    queued.history().depth = 8;
    inbox = p.reader(p.topic<msg::RadioInboxPubSubType>(dds::topics::perception(id, "radio")), queued);
    pheromone = p.reader(p.topic<msg::PheromonePerceptionPubSubType>(dds::topics::perception(id, "pheromone")),
                         dds::stream_reader_qos());
    progress = p.reader(p.topic<msg::RunProgressPubSubType>(dds::topics::kProgress), dds::stream_reader_qos());
  }

  int id;
  std::shared_ptr<spdlog::logger> log;
  config::HilParams hil;
  double telemetry_max_age_s;
  bool sender_positions;
  world::Arena arena;
  world::ArenaPose start;
  fdds::DataWriter* telemetry = nullptr;
  fdds::DataReader* inbox = nullptr;
  fdds::DataReader* pheromone = nullptr;
  fdds::DataReader* progress = nullptr;
  std::vector<protocol::ReceivedMessage> received;
  protocol::PheromoneLevels levels;
  std::optional<SteadyClock::time_point> last_perception;
  bool world_seen = false;
  // The local pose at arming, and the map it gives.
  world::LocalPose origin;
  double origin_down = 0;
  bool origin_valid = false;
  std::optional<world::HilFrame> frame;
  double outside_m = 0;
};

HilLink::HilLink(dds::Participant& participant, const config::Scenario& scenario, int agent_id,
                 std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(participant, scenario, agent_id, std::move(log))) {
  auto& m = *impl_;
  m.log->info("hardware in the loop: this vehicle arms at ({:.2f}, {:.2f}) m facing {:.1f} deg in the arena; it hovers "
              "more than {} m outside it",
              m.start.x, m.start.y, m.start.heading * 180 / M_PI, m.hil.leave_margin_m);
}

HilLink::~HilLink() = default;

void HilLink::update(const autopilot::Session& session, SteadyClock::time_point now) {
  auto& m = *impl_;
  const auto& t = session.telemetry();
  const double max_age = m.telemetry_max_age_s;
  // Until it first arms, the pose on the ground is the one that maps onto the start pose.
  if (!m.origin_valid && t.local_position.fresh(now, max_age) && t.attitude.fresh(now, max_age)) {
    m.origin = {t.local_position.message.x, t.local_position.message.y, t.attitude.message.yaw};
    m.origin_down = t.local_position.message.z;
    if (t.armed()) {
      m.origin_valid = true;
      m.frame.emplace(m.start, m.origin);
    }
  }
  // The world's radio inbox comes every world step: it is the run's heartbeat.
  msg::RadioInbox in;
  fdds::SampleInfo info;
  while (m.inbox->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || in.agent_id() != m.id) continue;
    auto messages = dds::inbox_of(in);
    for (auto& r : messages) {
      if (m.received.size() < protocol::kMaxInbox) m.received.push_back(std::move(r));
    }
    if (!m.last_perception) m.log->info("the world's run has started: the controller takes command");
    m.last_perception = now;
  }
  msg::PheromonePerception ph;
  while (m.pheromone->take_next_sample(&ph, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data && ph.agent_id() == m.id) m.levels = {ph.available(), ph.ahead(), ph.left(), ph.right()};
  }
  msg::RunProgress progress;
  while (m.progress->take_next_sample(&progress, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data && progress.state() == msg::RUN_FINISHED && !finished_) {
      finished_ = true;
      m.log->info("the world reports the run finished at step {} ({:.1f} % covered)", progress.step(),
                  100 * progress.covered_fraction());
    }
  }
  fdds::SubscriptionMatchedStatus matched;
  m.progress->get_subscription_matched_status(matched);
  if (matched.current_count > 0) m.world_seen = true;
  if (m.world_seen && matched.current_count == 0 && m.last_perception && !finished_ && !world_lost_) {
    world_lost_ = true;
    m.log->error("lost the world simulator (its DDS participant is gone)");
  }

  if (m.frame && t.local_position.fresh(now, max_age)) {
    const auto p = m.frame->position(t.local_position.message.x, t.local_position.message.y);
    m.outside_m = world::distance_outside(m.arena, p);
  }
  if (hold_ != HilHold::None || !session.controller_may_run() || finished_) return;
  if (m.outside_m > m.hil.leave_margin_m) {
    hold_ = HilHold::LeftArena;
    m.log->error("the vehicle is {:.2f} m outside the virtual arena (hil.leave_margin_m {}): hovering until the run ends",
                 m.outside_m, m.hil.leave_margin_m);
  } else if (m.last_perception && seconds(now - *m.last_perception) > m.hil.perception_timeout_s) {
    hold_ = HilHold::NoPerception;
    m.log->error("no perception from the world for {:.1f} s (hil.perception_timeout_s {}): hovering until the run ends",
                 seconds(now - *m.last_perception), m.hil.perception_timeout_s);
  }
}

bool HilLink::controller_may_run() const {
  return impl_->last_perception.has_value() && hold_ == HilHold::None && !run_over();
}

void HilLink::fill(protocol::SensorBundle& bundle) {
  auto& m = *impl_;
  bundle.sender_positions = m.sender_positions;
  bundle.pheromone = m.levels;
  bundle.inbox = std::move(m.received);
  m.received.clear();
}

void HilLink::publish(const autopilot::Session& session, const protocol::Command* command, std::int64_t step,
                      SteadyClock::time_point now) {
  auto& m = *impl_;
  const auto& t = session.telemetry();
  if (!t.local_position.at || !t.attitude.at) return;
  const auto& lp = t.local_position.message;
  const auto& at = t.attitude.message;
  const bool in_command = session.controller_may_run() && controller_may_run();
  msg::VehicleTelemetry s;
  s.stamp_s(wall_clock_s());
  s.agent_id(m.id);
  s.step(step);
  s.position_ned().x(lp.x), s.position_ned().y(lp.y), s.position_ned().z(lp.z);
  s.velocity_ned().x(lp.vx), s.velocity_ned().y(lp.vy), s.velocity_ned().z(lp.vz);
  s.yaw(at.yaw);
  s.yaw_rate(at.yawspeed);
  s.altitude(session.altitude(now));
  s.origin_ned().x(m.origin.north), s.origin_ned().y(m.origin.east), s.origin_ned().z(m.origin_down);
  s.origin_yaw(m.origin.yaw);
  s.origin_valid(m.origin_valid);
  s.flying(session.controller_may_run());
  s.sampling(in_command && command && command->sampling);
  s.hold(static_cast<std::uint8_t>(hold_));
  s.outside_m(m.outside_m);
  s.parent(in_command && command ? command->parent : -1);
  s.link_age_s(t.heartbeat.at ? seconds(now - *t.heartbeat.at) : -1.0);
  m.telemetry->write(&s);
}

}  // namespace swarmsweep::vehicle
