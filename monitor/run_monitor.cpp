#include "run_monitor.hpp"

#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <unistd.h>

#include <chrono>
#include <thread>

namespace swarmsweep::monitor {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

struct RunMonitor::Impl {
  Impl(int domain, std::shared_ptr<spdlog::logger> l)
      : log(std::move(l)), participant(domain, "swarmsweep-monitor", 0, dds::kMonitorParticipantId) {
    progress_reader = participant.reader(participant.topic<msg::RunProgressPubSubType>(dds::topics::kProgress),
                                         dds::stream_reader_qos());
    result_reader = participant.reader(participant.topic<msg::RunResultPubSubType>(dds::topics::kResult),
                                       dds::state_reader_qos(4));
    ack_writer = participant.writer(participant.topic<msg::MonitorAckPubSubType>(dds::topics::kMonitorAck),
                                    dds::state_writer_qos());
  }
  std::shared_ptr<spdlog::logger> log;
  dds::Participant participant;
  fdds::DataReader* progress_reader = nullptr;
  fdds::DataReader* result_reader = nullptr;
  fdds::DataWriter* ack_writer = nullptr;
  bool world_lost = false;
  std::int64_t last_step = -1;

  // The world's progress writer was matched, and is no more: its participant lease ran out (a
  // world that ends cleanly publishes its result first).
  bool world_gone() {
    fdds::SubscriptionMatchedStatus st;
    progress_reader->get_subscription_matched_status(st);
    return st.total_count > 0 && st.current_count == 0;
  }
};

RunMonitor::RunMonitor(int domain, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(domain, std::move(log))) {}

RunMonitor::~RunMonitor() = default;

std::optional<report::ReceivedResult> RunMonitor::wait(const std::function<void(const ProgressView&)>& on_progress,
                                                       double every_s, double timeout_s,
                                                       const std::atomic<bool>& stop) {
  auto& m = *impl_;
  const auto start = Clock::now();
  auto last_shown = start - std::chrono::hours(1);
  msg::RunProgress progress;
  msg::RunResult result;
  fdds::SampleInfo info;
  bool heard = false;
  while (!stop) {
    if (m.result_reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 100'000'000))) {
      while (m.result_reader->take_next_sample(&result, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) return report::from_wire(result);
      }
    }
    bool fresh = false;
    while (m.progress_reader->take_next_sample(&progress, &info) == ReturnCode_t::RETCODE_OK) {
      fresh = fresh || info.valid_data;
      if (info.valid_data) m.last_step = progress.step();
    }
    heard = heard || fresh;
    // Only once the world has reported: while hundreds of agents join through one discovery
    // server, the world's short lease can run out here and come back.
    if (heard && m.world_gone()) {
      m.world_lost = true;
      return std::nullopt;
    }
    if (fresh && on_progress && std::chrono::duration<double>(Clock::now() - last_shown).count() >= every_s) {
      on_progress({progress.step(), progress.time_s(), progress.covered_fraction(), progress.steps_per_s(),
                   progress.live_agents(), progress.total_agents()});
      last_shown = Clock::now();
    }
    if (timeout_s > 0 && std::chrono::duration<double>(Clock::now() - start).count() > timeout_s) break;
  }
  return std::nullopt;
}

dds::Participant& RunMonitor::participant() { return impl_->participant; }

bool RunMonitor::world_lost() const { return impl_->world_lost; }

std::int64_t RunMonitor::last_step() const { return impl_->last_step; }

void RunMonitor::acknowledge(std::int64_t steps) {
  msg::MonitorAck ack;
  ack.monitor_id(static_cast<std::int32_t>(getpid()));
  ack.result_steps(steps);
  impl_->ack_writer->write(&ack);
  // Give the reliable writer a moment to deliver before the participant is destroyed.
  impl_->ack_writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
}

}  // namespace swarmsweep::monitor
