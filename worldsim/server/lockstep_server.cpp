#include "lockstep_server.hpp"

#include "agent_processes.hpp"
#include "hil_bridge.hpp"
#include "local_link_server.hpp"
#include "swarmsweep/dds/convert.hpp"
#include "swarmsweep/record/world_frames.hpp"
#include "view_publisher.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/report/result_wire.hpp"
#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
#include <optional>
#include <mutex>
#include <set>
#include <thread>

namespace swarmsweep::server {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

AgentProcesses::WriterId writer_of(const fdds::SampleInfo& info) {
  const auto& guid = info.sample_identity.writer_guid();
  AgentProcesses::WriterId w{};
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), w.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), w.begin() + 12);
  return w;
}
}  // namespace

struct LockstepServer::Impl : fdds::DataReaderListener {
  Impl(const config::Scenario& s, std::shared_ptr<spdlog::logger> l)
      : scenario(s), log(std::move(l)), link(open_link(s, log)), participant(s.lockstep.domain, "swarmsweep-world", s.lockstep.world_lease_s, dds::kWorldParticipantId),
        answered(static_cast<std::size_t>(s.agents), 0), commands(static_cast<std::size_t>(s.agents)), processes(s.agents) {
    const int n = s.agents;
    if (!s.hil.vehicles.empty()) hil.emplace(participant, s, log);
    const auto sensor_qos = dds::lockstep_writer_qos();
    for (int id = 0; id < n; ++id) {
      sensor_writers.push_back(participant.writer(
          participant.topic<msg::SensorStepPubSubType>(dds::topics::sensors(id)), sensor_qos));
    }
    // One command and one status topic per agent (dds::topics): permissions can then tie each to
    // that agent's certificate. The reader, not the payload, says whose answer it is.
    auto reader_qos = dds::lockstep_reader_qos(1);
    reader_qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    for (int id = 0; id < n; ++id) {
      command_readers.push_back(participant.reader(
          participant.topic<msg::CommandStepPubSubType>(dds::topics::commands(id)), reader_qos));
      // Room for a few status instances: a forged agent_id takes one, and must not crowd out the real one.
      status_readers.push_back(participant.reader(
          participant.topic<msg::AgentStatusPubSubType>(dds::topics::agent_status(id)), dds::state_reader_qos(8)));
      agent_of[command_readers.back()] = {id, true};
      agent_of[status_readers.back()] = {id, false};
    }
    // Listeners only once the map is complete; a status that came before is taken here.
    for (int id = 0; id < n; ++id) {
      command_readers[static_cast<std::size_t>(id)]->set_listener(this);
      status_readers[static_cast<std::size_t>(id)]->set_listener(this);
      take_status(id);
    }
    ack_reader = participant.reader(participant.topic<msg::MonitorAckPubSubType>(dds::topics::kMonitorAck),
                                    dds::state_reader_qos(64));
    ack_reader->set_listener(this);
    progress_writer = participant.writer(participant.topic<msg::RunProgressPubSubType>(dds::topics::kProgress),
                                         dds::stream_writer_qos());
    result_writer = participant.writer(participant.topic<msg::RunResultPubSubType>(dds::topics::kResult),
                                       dds::state_writer_qos());
    join_presence();
  }

  // Before the DDS participant: an agent tries the link once it sees the world's participant.
  static std::unique_ptr<LocalLinkServer> open_link(const config::Scenario& s, const std::shared_ptr<spdlog::logger>& log) {
    if (s.lockstep.transport != "local") return nullptr;
    // DDS-Security's permissions tie each agent's topics to its certificate; a Unix socket
    // cannot, so a secured run keeps every step on DDS.
    if (dds::default_profile_secured()) {
      log->warn("lockstep.transport local is ignored: this run is secured (DDS-Security)");
      return nullptr;
    }
    return std::make_unique<LocalLinkServer>(s.lockstep.domain, s.agents, log);
  }

  // The members below `participant` go first: stop the callbacks, and wait out one in progress.
  ~Impl() override {
    link.reset();  // its receive thread calls into this object
    for (auto* r : command_readers) r->set_listener(nullptr);
    for (auto* r : status_readers) r->set_listener(nullptr);
    if (ack_reader) ack_reader->set_listener(nullptr);
    std::lock_guard lock(mutex);
  }

  void on_data_available(fdds::DataReader* reader) override {
    guarded([&] {
      if (reader == ack_reader) return take_acks();
      if (auto it = agent_of.find(reader); it != agent_of.end()) {
        if (it->second.commands) take_commands(it->second.id);
        else take_status(it->second.id);
      }
    });
  }

  // An exception must not leave a Fast DDS thread (that is std::terminate): the run ends with it.
  template <class F>
  void guarded(F&& body) {
    try {
      body();
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex);
      end_run_locked(e.what());
    }
  }

  void end_run_locked(const std::string& error) {
    if (fatal_error.empty()) fatal_error = error;
    stepping = false;
    done = true;
    cv.notify_all();
  }

  // An answer for an agent whose UAV flies, from another writer than the one answering for it:
  // two processes fly one UAV, and the run ends (true). After a silence it is a restarted agent
  // (free-running, a late agent takes the run whatever the step).
  bool second_answerer_locked(int id, const AgentProcesses::WriterId& writer) {
    if (!expected.count(id)) return false;
    switch (processes.answered_by(id, writer, Clock::now(), kRestartQuietS)) {
      case AgentProcesses::Answer::WhileAnswering:
        end_run_locked(processes.two_answering(id, writer));
        return true;
      case AgentProcesses::Answer::AfterSilence:
        log->warn("agent {} answers from another process, its last one silent over {:g} s: taken as restarted", id,
                  kRestartQuietS);
        return false;
      default:
        return false;
    }
  }

  // A sample on agent `topic_id`'s topic that names another agent is forged (or a bug): dropped.
  bool forged_locked(int topic_id, int payload_id, const char* what) {
    if (payload_id == topic_id) return false;
    if (forgeries_reported.insert(topic_id).second) {
      log->warn("{} on agent {}'s topic claim to be agent {}'s: dropped", what, topic_id, payload_id);
    }
    return true;
  }

  // Runs in Fast DDS's receive thread; the last answer of a step also advances the world and
  // publishes the next step from here, which saves a thread hand-off per step.
  void take_commands(int id) {
    msg::CommandStep wire;
    fdds::SampleInfo info;
    std::lock_guard lock(mutex);
    auto* reader = command_readers[static_cast<std::size_t>(id)];
    while (reader->take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || forged_locked(id, wire.agent_id(), "commands")) continue;
      if (second_answerer_locked(id, writer_of(info))) return;
      if (!awaited_locked(id, wire.step())) continue;
      commands[static_cast<std::size_t>(id)] = dds::from_wire(wire);
      answered_locked(id);
    }
    if (stepping && !scenario.free_running() && answered_count >= expected.size()) complete_step_locked();
  }

  // The local link's receive thread: one answer.
  void take_link_answer(int id, const protocol::Command& command) {
    std::lock_guard lock(mutex);
    if (forged_locked(id, command.agent_id, "answers over the local link")) return;
    if (second_answerer_locked(id, AgentProcesses::kLocalLink) || !awaited_locked(id, command.step)) return;
    commands[static_cast<std::size_t>(id)] = command;
    answered_locked(id);
    if (stepping && !scenario.free_running() && answered_count >= expected.size()) complete_step_locked();
  }

  void lose_link(int id, const std::string& why) {
    std::lock_guard lock(mutex);
    if (stepping && expected.count(id)) log->warn("agent {}: {}", id, why);
    lost.emplace(id, "local link closed");
    cv.notify_one();
  }

  bool awaited_locked(int id, std::int64_t step) const {
    return stepping && step == current_step && !answered[static_cast<std::size_t>(id)] && expected.count(id);
  }

  void answered_locked(int id) {
    const auto i = static_cast<std::size_t>(id);
    answered[i] = 1;
    last_answer[i] = Clock::now();
    ++answered_count;
  }

  bool over_link(int id) const { return link && link->joined(id); }

  // Publishes the world's current step to every live agent, or ends the run.
  void begin_step_locked() {
    if (run->finished() || stop_requested) {
      stepping = false;
      done = true;
      cv.notify_all();
      return;
    }
    const auto& w = run->world();
    current_step = w.step();
    expected.clear();
    for (int id = 0; id < scenario.agents; ++id) {
      if (w.uavs()[static_cast<std::size_t>(id)].alive && !real(id)) expected.insert(id);
    }
    std::fill(answered.begin(), answered.end(), 0);
    answered_count = 0;
    step_start = Clock::now();
    for (int id : std::set<int>(expected)) publish(id, w.bundle(static_cast<std::size_t>(id)));
  }

  // Every live agent has answered: integrate, report progress, go on.
  void complete_step_locked() {
    for (std::size_t i = 0; i < pointers.size(); ++i) pointers[i] = answered[i] ? &commands[i] : nullptr;
    if (hil) hil->before_advance(*run, commands, pointers);
    run->advance(pointers);
    if (hil) hil->after_advance(run->world());
    const auto& w = run->world();
    if (w.step() % scenario.lockstep.progress_every_steps == 0 || run->finished()) report_progress();
    begin_step_locked();
  }

  void report_progress() {
    const auto& w = run->world();
    const double wall = seconds_since(lockstep_start);
    LockstepProgress p{w.step(), w.time_s(), w.coverage().covered_fraction(), w.step() / std::max(wall, 1e-9),
                       w.live_count()};
    write_progress(p, run->finished() ? msg::RUN_FINISHED : msg::RUN_RUNNING);
    if (on_progress) on_progress(p);
  }

  // Free-running mode (demos, HIL): the world steps on the wall clock; an agent that has not
  // answered in time keeps its previous setpoint; one silent for deadline_s is declared failed.
  void supervise_free_running_locked() {
    fail_lost_locked();
    if (seconds_since(step_start) < run->world().period_s()) return;
    for (int id : std::set<int>(expected)) {
      if (seconds_since(last_answer[static_cast<std::size_t>(id)]) > scenario.lockstep.deadline_s) {
        log->warn("agent {} silent for {} s at step {}: its UAV is removed", id, scenario.lockstep.deadline_s,
                  current_step);
        expected.erase(id);
        run->fail_agent(id, "missed the deadline");
      }
    }
    complete_step_locked();
  }

  // A lost agent that has answered this step already is removed at the next one.
  void fail_lost_locked() {
    for (auto it = lost.begin(); it != lost.end();) {
      const int id = it->first;
      if (!expected.count(id)) {
        it = lost.erase(it);
        continue;
      }
      if (answered[static_cast<std::size_t>(id)]) {
        ++it;
        continue;
      }
      log->warn("agent {} lost ({}) at step {}: its UAV is removed", id, it->second, current_step);
      expected.erase(id);
      run->fail_agent(id, it->second);
      it = lost.erase(it);
    }
  }

  // Called by the supervising thread: liveliness losses, re-sends and deadlines.
  void supervise_locked() {
    if (scenario.free_running()) {
      supervise_free_running_locked();
      return;
    }
    fail_lost_locked();
    const bool late = seconds_since(step_start) > scenario.lockstep.deadline_s;
    std::vector<int> silent;
    for (int id : expected) {
      if (!answered[static_cast<std::size_t>(id)]) silent.push_back(id);
    }
    for (int id : silent) {
      if (late) {
        log->warn("agent {} missed the {} s deadline at step {}: its UAV is removed", id,
                  scenario.lockstep.deadline_s, current_step);
        expected.erase(id);
        run->fail_agent(id, "missed the deadline");
      } else if (!over_link(id) && seconds_since(step_start) > scenario.lockstep.resend_s) {  // a link loses nothing
        publish(id, run->world().bundle(static_cast<std::size_t>(id)));
        ++resends;
      }
    }
    if (answered_count >= expected.size()) complete_step_locked();
  }

  // Lock order: a reader's own lock, then `mutex`. Fast DDS holds the reader's lock while it calls
  // the listener, so the samples are taken before `mutex` is locked (the constructor calls this
  // too, and the opposite order deadlocked a world at start-up). Never call a reader with `mutex` held.
  void take_status(int id) {
    std::vector<std::pair<msg::AgentStatus, AgentProcesses::WriterId>> received;
    msg::AgentStatus status;
    fdds::SampleInfo info;
    auto* reader = status_readers[static_cast<std::size_t>(id)];
    while (reader->take_next_sample(&status, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) received.emplace_back(status, writer_of(info));
    }
    std::lock_guard lock(mutex);
    for (const auto& [status, writer] : received) {
      if (forged_locked(id, status.agent_id(), "status reports")) continue;
      if (status.approach() != scenario.approach) {
        log->error("agent {} runs '{}' but this run is '{}': ignored", id, status.approach(), scenario.approach);
        continue;
      }
      const std::string who = "pid " + std::to_string(status.pid()) + " on " + status.host();
      if (status.state() == msg::AGENT_READY && processes.said_ready(id, writer, who, Clock::now())) {
        log->warn("another process ({}) says it is agent {} too", who, id);
      }
      if (status.state() == msg::AGENT_READY && !ready.count(id)) {
        ready.insert(id);
        log->info("agent {} ready ({}, backend {})", id, who, status.backend());
      } else if (status.state() == msg::AGENT_FAILED) {
        lost.emplace(id, "liveliness lost");
        log->warn("agent {} reports failure: {}", id, status.message());
      }
    }
    cv.notify_one();
  }

  void take_acks() {
    msg::MonitorAck ack;
    fdds::SampleInfo info;
    bool any = false;
    while (ack_reader->take_next_sample(&ack, &info) == ReturnCode_t::RETCODE_OK) any = any || info.valid_data;
    std::lock_guard lock(mutex);
    acked = acked || any;
    cv.notify_one();
  }

  void on_liveliness_changed(fdds::DataReader* reader, const fdds::LivelinessChangedStatus& status) override {
    if (status.not_alive_count_change <= 0) return;
    auto it = agent_of.find(reader);
    if (it == agent_of.end() || !it->second.commands) return;
    guarded([&] {
      std::lock_guard lock(mutex);
      lost.emplace(it->second.id, "liveliness lost");
      cv.notify_one();
    });
  }

  // Worlds on one domain see each other on dds::topics::kWorlds, where each has a writer and a
  // reader (nothing is sent): another world would step the same agents. Polled, not heard through
  // a listener: matches made while the reader is being created would not reach one.
  void join_presence() {
    try {
      auto* worlds = participant.topic<msg::RunProgressPubSubType>(dds::topics::kWorlds);
      presence_writer = participant.writer(worlds, dds::stream_writer_qos());
      presence_reader = participant.reader(worlds, dds::stream_reader_qos());
      presence_since = Clock::now();
    } catch (const std::exception& e) {
      log->warn("another world simulator on this domain will not be detected: {} (DDS permissions made before "
                "{} existed? make them again with deploy/security/make_security.sh)", e.what(), dds::topics::kWorlds);
    }
  }

  // Other worlds' presence writers matched now (the reader matches this world's own as well).
  // Never with `mutex` held.
  int other_worlds() const {
    if (!presence_reader) return 0;
    fdds::SubscriptionMatchedStatus status;
    presence_reader->get_subscription_matched_status(status);
    return std::max(0, status.current_count - (presence_writer ? 1 : 0));
  }

  // Before the first step: true once another world has been on the domain for a participant
  // lease and a second (a killed one stays matched until its lease runs out), with fatal_error set.
  bool other_world_stays_locked(int others) {
    const std::string what = "another world simulator is on DDS domain " + std::to_string(scenario.lockstep.domain);
    if (!lasted(other_world_since, others > 0, scenario.lockstep.world_lease_s + 1, what, "it")) return false;
    if (fatal_error.empty()) {
      fatal_error = "another world simulator is running on DDS domain " + std::to_string(scenario.lockstep.domain) +
                    ": give this run a domain of its own (lockstep.domain, --domain)";
      refused_for_another_world = true;
    }
    return true;
  }

  // Before the first step: true once two processes have kept saying they are one agent for
  // kReadyWindowS and a second (a killed agent restarted with its id falls silent), with
  // fatal_error set. Until then the join waits.
  bool duplicate_stays_locked(const std::optional<std::string>& duplicate) {
    const std::string what = duplicate ? duplicate->substr(0, duplicate->find(':')) : "";
    if (!lasted(duplicate_since, duplicate.has_value(), kReadyWindowS + 1, what, "one of them")) return false;
    end_run_locked(*duplicate);
    return true;
  }

  // A condition before the first step that is fatal once it has lasted over `patience_s`: `since`
  // is when it began (reset once it is gone), and its beginning is said once.
  bool lasted(std::optional<Clock::time_point>& since, bool present, double patience_s, const std::string& what,
              const char* whom) {
    if (!present) {
      since.reset();
      return false;
    }
    if (!since) {
      since = Clock::now();
      log->warn("{}: waiting up to {:g} s for {} to go", what, patience_s, whom);
    }
    return seconds_since(*since) > patience_s;
  }

  // Also a second: another world's presence may be discovered after the agents' READY (a running
  // run's agents have said it, transient local), and this world must not step before it could be.
  void wait_out_other_worlds(const std::atomic<bool>& stop) {
    for (;;) {
      const int others = other_worlds();
      {
        std::lock_guard lock(mutex);
        const bool settled = !presence_reader || seconds_since(presence_since) >= kPresenceSettleS;
        if (stop || !fatal_error.empty() || (others == 0 && settled) || other_world_stays_locked(others)) return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  // Once this world steps no more, a new one may start on the domain while this one lingers.
  void leave_presence() {
    if (!presence_writer) return;
    participant.delete_writer(presence_writer);
    presence_writer = nullptr;
  }

  bool real(int id) const { return hil && hil->real(id); }

  // Joined: a simulated agent is ready and reads its sensor topic; a real vehicle's agent reports
  // its controller in command.
  bool joined_locked(int id) {
    if (real(id)) return hil->joined(id);
    return ready.count(id) && (over_link(id) || sensors_matched(id));
  }

  bool sensors_matched(int id) {
    fdds::PublicationMatchedStatus st;
    sensor_writers[static_cast<std::size_t>(id)]->get_publication_matched_status(st);
    return st.current_count > 0;
  }

  // Fills the sample in place in the writer's pool (a loan): no copy into a staging sample.
  // A write that throws costs that agent its UAV, never the run.
  void publish(int id, const protocol::SensorBundle& bundle) {
    auto* writer = sensor_writers[static_cast<std::size_t>(id)];
    try {
      if (over_link(id)) {
        const auto written = link->send_sensors(id, bundle);
        // A reader gone is the agent's death, also seen by the link's receive thread: same reason.
        if (written == protocol::Written::ReaderGone) remove_unreachable(id, "its local link closed", "local link closed");
        if (written == protocol::Written::Failed) remove_unreachable(id, "its local link is full", "local link write failed");
        return;
      }
      void* loaned = nullptr;
      if (writer->loan_sample(loaned, fdds::DataWriter::LoanInitializationKind::NO_LOAN_INITIALIZATION) !=
          ReturnCode_t::RETCODE_OK) {
        dds::to_wire(bundle, sensor_sample);
        writer->write(&sensor_sample);
        return;
      }
      auto* sample = static_cast<msg::SensorStep*>(loaned);
      dds::to_wire(bundle, *sample);
      sample->end_of_run(false);
      writer->write(sample);
    } catch (const std::exception& e) {
      remove_unreachable(id, e.what(), over_link(id) ? "local link write failed" : "DDS write failed");
    }
  }

  void remove_unreachable(int id, const std::string& why, const char* reason) {
    log->warn("writing step {} to agent {} failed ({}): its UAV is removed", current_step, id, why);
    expected.erase(id);
    run->fail_agent(id, reason);
  }

  void write_progress(const LockstepProgress& p, msg::RunState state) {
    msg::RunProgress wire;
    wire.step(p.step);
    wire.time_s(p.time_s);
    wire.covered_fraction(p.covered_fraction);
    wire.steps_per_s(p.steps_per_s);
    wire.live_agents(static_cast<std::int32_t>(p.live_agents));
    wire.total_agents(scenario.agents);
    wire.state(state);
    progress_writer->write(&wire);
  }

  void publish_finished() {
    const auto& w = run->world();
    write_progress({w.step(), w.time_s(), w.coverage().covered_fraction(), 0, w.live_count()}, msg::RUN_FINISHED);
  }

  void publish_end(int id) {
    if (over_link(id)) return link->send_end(id);
    sensor_sample = msg::SensorStep{};
    sensor_sample.agent_id(id);
    sensor_sample.step(run->world().step());  // 0: the run never began (agents then leave too)
    sensor_sample.end_of_run(true);
    try {
      sensor_writers[static_cast<std::size_t>(id)]->write(&sensor_sample);
    } catch (const std::exception&) {
      // Best effort: an agent that misses the end leaves when the world's participant goes.
    }
  }

  config::Scenario scenario;
  std::shared_ptr<spdlog::logger> log;
  std::unique_ptr<LocalLinkServer> link;  // lockstep.transport local; reset first in ~Impl
  dds::Participant participant;
  std::vector<fdds::DataWriter*> sensor_writers;
  struct Source {
    int id;
    bool commands;  // else status
  };
  std::vector<fdds::DataReader*> command_readers, status_readers;
  std::map<const fdds::DataReader*, Source> agent_of;  // filled before any listener runs, then read-only
  fdds::DataReader* ack_reader = nullptr;
  fdds::DataWriter* progress_writer = nullptr;
  fdds::DataWriter* result_writer = nullptr;
  fdds::DataWriter* presence_writer = nullptr;
  fdds::DataReader* presence_reader = nullptr;
  std::optional<Clock::time_point> other_world_since;  // seen on the domain since, before the first step
  bool refused_for_another_world = false;  // then the agents heard are not this run's: no end is sent to them
  Clock::time_point presence_since;
  static constexpr double kPresenceSettleS = 1.0;
  msg::SensorStep sensor_sample;

  std::mutex mutex;
  std::condition_variable cv;
  std::optional<world::CoverageRun> run;
  std::optional<HilBridge> hil;
  std::function<void(const LockstepProgress&)> on_progress;
  std::vector<const protocol::Command*> pointers;
  bool stepping = false;
  bool done = false;
  bool stop_requested = false;
  Clock::time_point step_start, lockstep_start;
  std::int64_t resends = 0;
  std::int64_t current_step = -1;
  std::set<int> expected;  // live agents that must answer current_step
  std::vector<std::uint8_t> answered;
  std::vector<Clock::time_point> last_answer;
  std::size_t answered_count = 0;
  std::vector<protocol::Command> commands;
  std::set<int> ready;
  std::map<int, std::string> lost;  // and why: the agent is removed at its next unanswered step
  std::set<int> forgeries_reported;
  AgentProcesses processes;
  std::optional<Clock::time_point> duplicate_since;  // two processes said they are one agent, before the first step
  static constexpr double kReadyWindowS = 3.0;   // agents repeat READY every second until the world steps
  static constexpr double kRestartQuietS = 1.0;  // an agent's answers this far apart: another process took over
  bool acked = false;
  std::string fatal_error;  // from a callback: ends the run
};

LockstepServer::LockstepServer(const config::Scenario& scenario, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(scenario, std::move(log))) {}

LockstepServer::~LockstepServer() = default;

world::RunRecord LockstepServer::run(const std::function<void(const LockstepProgress&)>& on_progress,
                                     const std::atomic<bool>& stop) {
  auto& m = *impl_;
  const auto& s = m.scenario;
  m.run.emplace(s);
  // Real vehicles stand at their start poses until their telemetry says otherwise.
  for (const auto& v : s.hil.vehicles) {
    const auto id = static_cast<std::size_t>(v.id);
    m.run->world().set_measured(id, m.run->world().uavs()[id]);
  }
  record::Recorder recorder(m.run->world(), s.approach, s.seed);
  recorder.add(m.run->world());
  ViewPublisher view(m.participant, record::header_of(m.run->world(), s.approach, s.seed), s.lockstep.view_hz,
                     s.lockstep.view_heatmap_hz);
  m.run->on_step = [&](const world::World& w) {
    recorder.add(w);
    view.on_step(w, w.step() / std::max(seconds_since(m.lockstep_start), 1e-9), m.run->finished(),
                 m.hil ? &m.hil->link_ages() : nullptr);
  };
  // The hook refers to this frame's recorder and view: it must not outlive them, even on a throw.
  struct Unhook {
    world::CoverageRun& run;
    ~Unhook() { run.on_step = nullptr; }
  } unhook{*m.run};
  m.on_progress = on_progress;
  m.pointers.assign(static_cast<std::size_t>(s.agents), nullptr);
  const auto n = static_cast<std::size_t>(s.agents);

  // Join: every agent ready and its sensor topic matched, or the join timeout.
  const auto join_start = Clock::now();
  auto last_report = join_start;
  for (;;) {
    std::size_t joined = 0;
    std::optional<std::string> duplicate;
    const int others = m.other_worlds();
    {
      std::unique_lock lock(m.mutex);
      m.cv.wait_for(lock, std::chrono::milliseconds(50));
      for (int id = 0; id < s.agents; ++id) joined += m.joined_locked(id);
      // With another world on the domain, its agents' READY reaches this world too: that world decides.
      if (others == 0) duplicate = m.processes.live_duplicate(Impl::kReadyWindowS, Clock::now());
      if (m.other_world_stays_locked(others) || m.duplicate_stays_locked(duplicate) || !m.fatal_error.empty()) break;
    }
    if ((joined == n && !duplicate) || stop) break;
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
  m.wait_out_other_worlds(stop);
  timing_.join_wall_s = seconds_since(join_start);
  if (m.link) {
    m.link->start([&m](int id, const protocol::Command& c) { m.guarded([&] { m.take_link_answer(id, c); }); },
                  [&m](int id, const std::string& why) { m.guarded([&] { m.lose_link(id, why); }); });
  }

  std::unique_lock lock(m.mutex);
  for (int id = 0; id < s.agents; ++id) {
    if (!m.joined_locked(id)) m.run->fail_agent(id, "never joined");
  }
  timing_.joined = m.run->world().live_count();
  for (int id = 0; id < s.agents; ++id) timing_.over_local_link += m.run->world().uavs()[static_cast<std::size_t>(id)].alive && m.over_link(id);
  const bool refused = !m.fatal_error.empty();  // before the first step
  if (!refused) m.log->info("lockstep starts with {} agents ({} over the local link)", timing_.joined, timing_.over_local_link);
  m.lockstep_start = Clock::now();
  m.last_answer.assign(n, m.lockstep_start);
  m.stepping = m.fatal_error.empty() && timing_.joined > 0 && !stop;
  if (m.stepping) m.begin_step_locked();
  else m.done = true;
  const auto resend = std::chrono::duration<double>(
      s.free_running() ? std::min(s.lockstep.resend_s, s.period_s() / 10) : s.lockstep.resend_s);
  while (!m.done) {
    m.cv.wait_for(lock, resend);
    if (stop) m.stop_requested = true;
    if (m.done) break;
    if (m.stop_requested) {
      m.stepping = false;
      break;
    }
    m.supervise_locked();
  }
  timing_.error = m.fatal_error;
  timing_.interrupted = m.stop_requested && !m.run->finished();
  timing_.wall_s = seconds_since(m.lockstep_start);
  timing_.steps_per_s = m.run->world().step() / std::max(timing_.wall_s, 1e-9);
  timing_.resends = m.resends;
  auto record = m.run->record();
  record.recording = recorder.finish();
  lock.unlock();

  // Best effort: say it a few times; agents also leave on their own when the world goes quiet.
  // Real vehicles' agents land on the final progress report.
  for (int repeat = 0; repeat < 3 && !m.refused_for_another_world; ++repeat) {
    for (int id = 0; id < s.agents; ++id) {
      if (!m.real(id)) m.publish_end(id);
    }
    if (m.hil) m.publish_finished();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  m.leave_presence();
  return record;
}

nlohmann::json LockstepServer::hil_report() const {
  return impl_->hil ? impl_->hil->report() : nlohmann::json();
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
