#include "lockstep_server.hpp"

#include "swarmsweep/dds/convert.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/report/result_wire.hpp"
#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <thread>

namespace swarmsweep::server {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

struct LockstepServer::Impl : fdds::DataReaderListener {
  Impl(const config::Scenario& s, std::shared_ptr<spdlog::logger> l)
      : scenario(s), log(std::move(l)), participant(s.lockstep.domain, "swarmsweep-world"),
        answered(static_cast<std::size_t>(s.agents), 0), commands(static_cast<std::size_t>(s.agents)) {
    const int n = s.agents;
    for (int id = 0; id < n; ++id) {
      sensor_writers.push_back(participant.writer(
          participant.topic<msg::SensorStepPubSubType>(dds::topics::sensors(id)), dds::lockstep_writer_qos()));
    }
    auto reader_qos = dds::lockstep_reader_qos(n + 8);
    reader_qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    command_reader = participant.reader(participant.topic<msg::CommandStepPubSubType>(dds::topics::kCommands),
                                        reader_qos, this);
    status_reader = participant.reader(participant.topic<msg::AgentStatusPubSubType>(dds::topics::kAgentStatus),
                                       dds::state_reader_qos(n + 8), this);
    ack_reader = participant.reader(participant.topic<msg::MonitorAckPubSubType>(dds::topics::kMonitorAck),
                                    dds::state_reader_qos(64), this);
    progress_writer = participant.writer(participant.topic<msg::RunProgressPubSubType>(dds::topics::kProgress),
                                         dds::stream_writer_qos());
    result_writer = participant.writer(participant.topic<msg::RunResultPubSubType>(dds::topics::kResult),
                                       dds::state_writer_qos());
  }

  void on_data_available(fdds::DataReader* reader) override {
    if (reader == command_reader) take_commands();
    else if (reader == status_reader) take_status();
    else if (reader == ack_reader) take_acks();
  }

  void take_commands() {
    msg::CommandStep wire;
    fdds::SampleInfo info;
    bool complete = false;
    {
      std::lock_guard lock(mutex);
      while (command_reader->take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        const int id = wire.agent_id();
        if (id < 0 || id >= scenario.agents) continue;
        writers_of[info.publication_handle] = id;
        const auto i = static_cast<std::size_t>(id);
        if (wire.step() != current_step || answered[i] || !expected.count(id)) continue;
        commands[i] = dds::from_wire(wire);
        answered[i] = 1;
        ++answered_count;
      }
      complete = answered_count >= expected.size();
    }
    if (complete) cv.notify_one();
  }

  void take_status() {
    msg::AgentStatus status;
    fdds::SampleInfo info;
    std::lock_guard lock(mutex);
    while (status_reader->take_next_sample(&status, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const int id = status.agent_id();
      if (id < 0 || id >= scenario.agents) {
        log->warn("ignoring agent {}: this run has agents 0..{}", id, scenario.agents - 1);
        continue;
      }
      if (status.approach() != scenario.approach) {
        log->error("agent {} runs '{}' but this run is '{}': ignored", id, status.approach(), scenario.approach);
        continue;
      }
      if (status.state() == msg::AGENT_READY && !ready.count(id)) {
        ready.insert(id);
        log->info("agent {} ready (pid {} on {}, backend {})", id, status.pid(), status.host(), status.backend());
      } else if (status.state() == msg::AGENT_FAILED) {
        lost.insert(id);
        log->warn("agent {} reports failure: {}", id, status.message());
      }
    }
    cv.notify_one();
  }

  void take_acks() {
    msg::MonitorAck ack;
    fdds::SampleInfo info;
    std::lock_guard lock(mutex);
    while (ack_reader->take_next_sample(&ack, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) acked = true;
    }
    cv.notify_one();
  }

  void on_liveliness_changed(fdds::DataReader* reader, const fdds::LivelinessChangedStatus& status) override {
    if (reader != command_reader || status.not_alive_count_change <= 0) return;
    std::lock_guard lock(mutex);
    if (auto it = writers_of.find(status.last_publication_handle); it != writers_of.end()) {
      lost.insert(it->second);
      cv.notify_one();
    }
  }

  bool sensors_matched(int id) {
    fdds::PublicationMatchedStatus st;
    sensor_writers[static_cast<std::size_t>(id)]->get_publication_matched_status(st);
    return st.current_count > 0;
  }

  void publish(int id, const protocol::SensorBundle& bundle) {
    dds::to_wire(bundle, sensor_sample);
    sensor_writers[static_cast<std::size_t>(id)]->write(&sensor_sample);
  }

  void publish_end(int id) {
    sensor_sample = msg::SensorStep{};
    sensor_sample.agent_id(id);
    sensor_sample.end_of_run(true);
    sensor_writers[static_cast<std::size_t>(id)]->write(&sensor_sample);
  }

  config::Scenario scenario;
  std::shared_ptr<spdlog::logger> log;
  dds::Participant participant;
  std::vector<fdds::DataWriter*> sensor_writers;
  fdds::DataReader* command_reader = nullptr;
  fdds::DataReader* status_reader = nullptr;
  fdds::DataReader* ack_reader = nullptr;
  fdds::DataWriter* progress_writer = nullptr;
  fdds::DataWriter* result_writer = nullptr;
  msg::SensorStep sensor_sample;

  std::mutex mutex;
  std::condition_variable cv;
  std::int64_t current_step = -1;
  std::set<int> expected;  // live agents that must answer current_step
  std::vector<std::uint8_t> answered;
  std::size_t answered_count = 0;
  std::vector<protocol::Command> commands;
  std::set<int> ready;
  std::set<int> lost;
  std::map<fdds::InstanceHandle_t, int> writers_of;
  bool acked = false;
};

LockstepServer::LockstepServer(const config::Scenario& scenario, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(scenario, std::move(log))) {}

LockstepServer::~LockstepServer() = default;

world::RunRecord LockstepServer::run(const std::function<void(const LockstepProgress&)>& on_progress,
                                     const std::atomic<bool>& stop) {
  auto& m = *impl_;
  const auto& s = m.scenario;
  world::CoverageRun run(s);
  const auto n = static_cast<std::size_t>(s.agents);

  // Join: every agent ready and its sensor topic matched, or the join timeout.
  const auto join_start = Clock::now();
  auto last_report = join_start;
  for (;;) {
    std::size_t joined = 0;
    {
      std::unique_lock lock(m.mutex);
      m.cv.wait_for(lock, std::chrono::milliseconds(50));
      for (int id : m.ready) joined += m.sensors_matched(id);
    }
    if (joined == n || stop) break;
    if (seconds_since(join_start) > s.lockstep.join_timeout_s) {
      m.log->warn("join timeout ({} s): {} of {} agents joined; the others are declared failed",
                  s.lockstep.join_timeout_s, joined, n);
      break;
    }
    if (seconds_since(last_report) > 2) {
      m.log->info("waiting for agents on domain {}: {}/{} joined", s.lockstep.domain, joined, n);
      last_report = Clock::now();
    }
  }
  timing_.join_wall_s = seconds_since(join_start);
  {
    std::lock_guard lock(m.mutex);
    for (int id = 0; id < s.agents; ++id) {
      if (!m.ready.count(id) || !m.sensors_matched(id)) run.fail_agent(id, "never joined");
    }
  }
  m.log->info("lockstep starts with {} agents", run.world().live_count());

  std::vector<const protocol::Command*> pointers(n, nullptr);
  const auto start = Clock::now();
  const auto resend = std::chrono::duration<double>(s.lockstep.resend_s);
  while (!run.finished() && !stop) {
    const auto& w = run.world();
    {
      std::lock_guard lock(m.mutex);
      m.current_step = w.step();
      m.expected.clear();
      for (int id = 0; id < s.agents; ++id) {
        if (w.uavs()[static_cast<std::size_t>(id)].alive) m.expected.insert(id);
      }
      std::fill(m.answered.begin(), m.answered.end(), 0);
      m.answered_count = 0;
    }
    for (int id : m.expected) m.publish(id, w.bundle(static_cast<std::size_t>(id)));
    const auto step_start = Clock::now();
    std::unique_lock lock(m.mutex);
    while (m.answered_count < m.expected.size() && !stop) {
      const bool all = m.cv.wait_for(lock, resend, [&] {
        return m.answered_count >= m.expected.size() || !m.lost.empty() || stop;
      });
      std::vector<int> failed;
      for (int id : m.lost) {
        if (m.expected.count(id) && !m.answered[static_cast<std::size_t>(id)]) failed.push_back(id);
      }
      m.lost.clear();
      for (int id : failed) {
        m.log->warn("agent {} lost (DDS liveliness) at step {}: its UAV is removed", id, w.step());
        m.expected.erase(id);
        run.fail_agent(id, "liveliness lost");
      }
      if (all) continue;
      const bool late = seconds_since(step_start) > s.lockstep.deadline_s;
      std::vector<int> silent;
      for (int id : m.expected) {
        if (!m.answered[static_cast<std::size_t>(id)]) silent.push_back(id);
      }
      for (int id : silent) {
        if (late) {
          m.log->warn("agent {} missed the {} s deadline at step {}: its UAV is removed", id,
                      s.lockstep.deadline_s, w.step());
          m.expected.erase(id);
          run.fail_agent(id, "missed the deadline");
        } else {
          lock.unlock();
          m.publish(id, w.bundle(static_cast<std::size_t>(id)));
          ++timing_.resends;
          lock.lock();
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) pointers[i] = m.answered[i] ? &m.commands[i] : nullptr;
    lock.unlock();
    run.advance(pointers);

    if (run.world().step() % s.lockstep.progress_every_steps == 0 || run.finished()) {
      const double wall = seconds_since(start);
      LockstepProgress p{run.world().step(), run.world().time_s(), run.world().coverage().covered_fraction(),
                         run.world().step() / std::max(wall, 1e-9), run.world().live_count()};
      msg::RunProgress wire;
      wire.step(p.step);
      wire.time_s(p.time_s);
      wire.covered_fraction(p.covered_fraction);
      wire.steps_per_s(p.steps_per_s);
      wire.live_agents(static_cast<std::int32_t>(p.live_agents));
      wire.total_agents(s.agents);
      wire.state(run.finished() ? msg::RUN_FINISHED : msg::RUN_RUNNING);
      m.progress_writer->write(&wire);
      if (on_progress) on_progress(p);
    }
  }
  timing_.wall_s = seconds_since(start);
  timing_.steps_per_s = run.world().step() / std::max(timing_.wall_s, 1e-9);
  // Best effort: say it a few times; agents also leave on their own when the world goes quiet.
  for (int repeat = 0; repeat < 3; ++repeat) {
    for (int id = 0; id < s.agents; ++id) m.publish_end(id);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return run.record();
}

bool LockstepServer::publish_result(const world::RunRecord& record, const nlohmann::json& metrics,
                                    const std::atomic<bool>& stop) {
  auto& m = *impl_;
  auto wire = report::to_wire(metrics, record);
  m.result_writer->write(&wire);
  const auto start = Clock::now();
  std::unique_lock lock(m.mutex);
  while (!m.acked && !stop && seconds_since(start) < m.scenario.lockstep.linger_s) {
    m.cv.wait_for(lock, std::chrono::milliseconds(100));
  }
  if (m.acked) {
    lock.unlock();
    // Let the reliable protocol finish its last acknowledgements before the participant goes.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return m.acked;
}

}  // namespace swarmsweep::server
