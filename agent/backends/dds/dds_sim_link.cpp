#include "dds_sim_link.hpp"

#include "swarmsweep/dds/convert.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace swarmsweep::agent {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::types::ReturnCode_t;

struct DdsSimLink::Impl : fdds::DataReaderListener {
  Impl(const SimLinkOptions& o, StepFunction f, std::shared_ptr<spdlog::logger> l)
      : options(o), step_fn(std::move(f)), log(std::move(l)),
        participant(o.domain, "swarmsweep-agent-" + std::to_string(o.id)) {
    auto writer_qos = dds::lockstep_writer_qos();
    writer_qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    writer_qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(2, 0);
    writer_qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(0, 500'000'000);
    command_writer = participant.writer(participant.topic<msg::CommandStepPubSubType>(dds::topics::kCommands), writer_qos);
    status_writer = participant.writer(participant.topic<msg::AgentStatusPubSubType>(dds::topics::kAgentStatus),
                                       dds::state_writer_qos());
    sensor_reader = participant.reader(participant.topic<msg::SensorStepPubSubType>(dds::topics::sensors(o.id)),
                                       dds::lockstep_reader_qos(1), this);
  }

  void announce(msg::AgentState state, const std::string& message = "") {
    msg::AgentStatus s;
    s.agent_id(options.id);
    s.state(state);
    s.approach(options.approach);
    s.backend("sim");
    char host[256] = {0};
    gethostname(host, sizeof host - 1);
    s.host(host);
    s.pid(static_cast<std::int32_t>(getpid()));
    s.message(message);
    status_writer->write(&s);
  }

  // Runs in Fast DDS's receive thread: answering here saves a thread hand-off per step.
  void on_data_available(fdds::DataReader*) override {
    fdds::SampleInfo info;
    while (sensor_reader->take_next_sample(&incoming, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::unique_lock lock(mutex);
      last_heard = Clock::now();
      heard_world = true;
      if (incoming.end_of_run()) {
        finished = true;
        cv.notify_all();
        continue;
      }
      if (outcome_error) continue;
      if (incoming.step() == last_step) {
        command_writer->write(&answer);  // the world re-sent a step: same answer
        continue;
      }
      if (incoming.step() < last_step) continue;
      try {
        const auto command = step_fn(dds::from_wire(incoming));
        dds::to_wire(command, answer);
      } catch (const std::exception& e) {
        log->error("controller failed at step {}: {}", incoming.step(), e.what());
        error_message = e.what();
        outcome_error = true;
        cv.notify_all();
        continue;
      }
      last_step = incoming.step();
      ++steps;
      command_writer->write(&answer);
    }
  }

  SimLinkOptions options;
  StepFunction step_fn;
  std::shared_ptr<spdlog::logger> log;
  dds::Participant participant;
  fdds::DataWriter* command_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;
  fdds::DataReader* sensor_reader = nullptr;
  msg::SensorStep incoming;
  msg::CommandStep answer;

  std::mutex mutex;
  std::condition_variable cv;
  std::int64_t last_step = -1;
  std::int64_t steps = 0;
  bool heard_world = false;
  bool finished = false;
  bool outcome_error = false;
  std::string error_message;
  Clock::time_point last_heard = Clock::now();
};

DdsSimLink::DdsSimLink(const SimLinkOptions& options, StepFunction step, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(options, std::move(step), std::move(log))) {}

DdsSimLink::~DdsSimLink() = default;

std::int64_t DdsSimLink::steps_done() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->steps;
}

LinkOutcome DdsSimLink::run(const std::atomic<bool>& stop) {
  auto& m = *impl_;
  m.announce(msg::AGENT_READY);
  const auto start = Clock::now();
  std::unique_lock lock(m.mutex);
  for (;;) {
    m.cv.wait_for(lock, std::chrono::milliseconds(100));
    if (m.finished) {
      lock.unlock();
      m.announce(msg::AGENT_FINISHED);
      return LinkOutcome::Finished;
    }
    if (m.outcome_error) {
      const std::string why = m.error_message;
      lock.unlock();
      m.announce(msg::AGENT_FAILED, why);
      return LinkOutcome::ControllerError;
    }
    if (stop) return LinkOutcome::Interrupted;
    const double since = std::chrono::duration<double>(Clock::now() - (m.heard_world ? m.last_heard : start)).count();
    if (!m.heard_world && since > m.options.wait_world_s) return LinkOutcome::NoWorld;
    if (m.heard_world && since > m.options.world_silent_s) return LinkOutcome::WorldSilent;
  }
}

}  // namespace swarmsweep::agent
