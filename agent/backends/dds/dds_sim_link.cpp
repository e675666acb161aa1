#include "dds_sim_link.hpp"

#include "swarmsweep/dds/convert.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweep/protocol/local_socket.hpp"
#include "swarmsweep/protocol/step_codec.hpp"
#include "swarmsweep.h"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

namespace swarmsweep::agent {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::types::ReturnCode_t;

struct DdsSimLink::Impl : fdds::DataReaderListener {
  Impl(const SimLinkOptions& o, StepFunction f, std::shared_ptr<spdlog::logger> l)
      : options(o), step_fn(std::move(f)), log(std::move(l)),
        participant(o.domain, "swarmsweep-agent-" + std::to_string(o.id), 0, dds::agent_participant_id(o.id)) {
    auto writer_qos = dds::lockstep_writer_qos();
    // Liveliness announcements go to every participant: a short lease costs lockstep throughput.
    writer_qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    writer_qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(o.liveliness_lease_s);
    writer_qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(o.liveliness_lease_s / 2);
    command_writer = participant.writer(participant.topic<msg::CommandStepPubSubType>(dds::topics::commands(o.id)), writer_qos);
    status_writer = participant.writer(participant.topic<msg::AgentStatusPubSubType>(dds::topics::agent_status(o.id)),
                                       dds::state_writer_qos());
    // The listener only once sensor_reader is set: a world already stepping agents with this id
    // sends steps the moment the reader matches, and Fast DDS called on_data_available from its
    // receive thread while create_datareader had not yet returned (a segfault, seen under load).
    sensor_reader = participant.reader(participant.topic<msg::SensorStepPubSubType>(dds::topics::sensors(o.id)),
                                       dds::lockstep_reader_qos(1));
    sensor_reader->set_listener(this);
    // What came before the listener: a match (never the mutex while asking the reader), a step.
    fdds::SubscriptionMatchedStatus matched;
    sensor_reader->get_subscription_matched_status(matched);
    if (matched.current_count > 0) {
      std::lock_guard lock(mutex);
      world_seen = true;
    }
    on_data_available(sensor_reader);
  }

  ~Impl() override {
    if (link_thread.joinable()) {
      link_stop = true;
      protocol::interrupt_reads(link_thread, link_done);
      link_thread.join();
    }
    protocol::close_ends(link);
  }

  // Joins the world's local link if there is one here; the world then steps this agent over it.
  // Before READY, so that the world knows which way to send when it sees READY.
  void try_local_link() {
    if (!options.local_link || link.valid()) return;
    {
      std::lock_guard lock(mutex);
      if (heard_world) return;
    }
    link = protocol::join_local_link(options.domain, options.id);
    if (!link.valid()) return;
    link_thread = std::thread([this] {
      link_loop();
      link_done = true;
    });
  }

  void link_loop() {
    protocol::FrameReader reader;
    protocol::SensorBundle bundle;
    for (;;) {
      const std::uint8_t* data = nullptr;
      std::size_t size = 0;
      while (!reader.next(data, size)) {
        const int got = reader.fill_blocking(link.read_fd, link_stop);
        if (got == 1) continue;
        if (got == -3) return;  // this link is being closed
        std::lock_guard lock(mutex);
        // Closed before any step: the world started without this link (or refused it); DDS goes on.
        if (link_steps && !finished && !closing) {
          world_lost = true;
          cv.notify_all();
        }
        return;
      }
      try {
        if (protocol::kind_of(data, size) == protocol::StepMessage::EndOfRun) {
          std::lock_guard lock(mutex);
          finished = true;
          cv.notify_all();
          return;
        }
        protocol::decode_sensors(data, size, bundle);
      } catch (const protocol::MalformedStep& e) {
        fail(std::string("the world's local link sent a malformed step: ") + e.what());
        return;
      }
      handle_over_link(bundle);
    }
  }

  void handle_over_link(const protocol::SensorBundle& bundle) {
    std::unique_lock lock(mutex);
    const auto arrival = arrival_locked(false, bundle.step);
    if (arrival == Arrival::Ignore || (arrival == Arrival::New && !step_locked(bundle))) return;
    link_steps = true;
    try {
      protocol::encode_answer(plain_answer, link_out);
    } catch (const std::exception& e) {
      fail_locked(std::string("controller failed: ") + e.what());
      return;
    }
    (void)protocol::write_frame(link.write_fd, link_out);  // a world gone is seen by link_loop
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

  // Runs in Fast DDS's receive thread (and once in the constructor): answering here saves a
  // thread hand-off per step.
  void on_data_available(fdds::DataReader*) override {
    try {
      take_steps();
    } catch (const std::exception& e) {  // never out of a Fast DDS thread: that is std::terminate
      fail(std::string("the DDS link failed: ") + e.what());
    }
  }

  // This run's world's writer of this agent's sensors unmatched before the end of the run: the
  // world's participant lease (lockstep.world_lease_s) ran out, so its process is gone. Another
  // world on the domain may stay matched, or leave: neither is this run's business.
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    std::lock_guard lock(mutex);
    if (status.current_count_change > 0) {
      world_seen = true;
      cv.notify_all();
      return;
    }
    if (status.current_count_change == 0) return;
    // Before the first step it is not fatal: with 200 agents joining through one discovery server,
    // the world's short lease ran out at agents while the server was busy, and came back.
    if (!heard_world || !world_writer || status.last_publication_handle != *world_writer) return;
    world_lost = true;
    cv.notify_all();
  }

  bool matched_both_ways() {
    fdds::PublicationMatchedStatus to_world;
    fdds::SubscriptionMatchedStatus from_world;
    status_writer->get_publication_matched_status(to_world);
    sensor_reader->get_subscription_matched_status(from_world);
    return to_world.current_count > 0 && from_world.current_count > 0;
  }

  void fail(const std::string& why) {
    std::lock_guard lock(mutex);
    fail_locked(why);
  }

  void fail_locked(const std::string& why) {
    if (outcome_error) return;
    error_message = why;
    outcome_error = true;
    cv.notify_all();
  }

  void take_steps() {
    // Zero-copy take: the samples are read in place in the world's shared pool, then returned.
    fdds::LoanableSequence<msg::SensorStep> samples;
    fdds::SampleInfoSeq infos;
    while (sensor_reader->take(samples, infos) == ReturnCode_t::RETCODE_OK) {
      for (fdds::LoanableCollection::size_type i = 0; i < samples.length(); ++i) {
        if (infos[i].valid_data) handle(samples[i], infos[i]);
      }
      sensor_reader->return_loan(samples, infos);
    }
  }

  enum class Arrival { Ignore, Repeat, New };

  // A step arrived (over either way): is it new, the last one again, or nothing to answer?
  Arrival arrival_locked(bool end_of_run, std::int64_t step) {
    if (closing) return Arrival::Ignore;
    last_heard = Clock::now();
    heard_world = true;
    if (end_of_run) {
      finished = true;
      cv.notify_all();
      return Arrival::Ignore;
    }
    if (outcome_error || step < last_step) return Arrival::Ignore;
    return step == last_step ? Arrival::Repeat : Arrival::New;
  }

  // Runs the controller once for a new step, into plain_answer; false if it failed.
  bool step_locked(const protocol::SensorBundle& bundle) {
    try {
      plain_answer = step_fn(bundle);
    } catch (const std::exception& e) {
      log->error("controller failed at step {}: {}", bundle.step, e.what());
      fail_locked(std::string("controller failed: ") + e.what());
      return false;
    }
    last_step = bundle.step;
    ++steps;
    return true;
  }

  // This run's world is the one whose step 0 this agent hears first: a run already going on the
  // domain is another's (its world steps other agents with this id), and a second world there
  // refuses to start, but what it sends before it sees this one must not reach this run either.
  // An end of run carries the world's step: at 0, before any step, it is a world that stopped in
  // its join, and the agent leaves with it.
  bool from_other_world_locked(const fdds::InstanceHandle_t& writer, std::int64_t step, bool end_of_run) {
    if (!world_writer && (step == 0 || options.free_running)) {
      if (!end_of_run) world_writer = writer;
      else if (steps == 0) return false;
    }
    if (world_writer && *world_writer == writer) return false;
    if (!other_world_reported) {
      log->warn("steps from another world simulator on DDS domain {} ignored (its step {}): not this agent's run",
                options.domain, step);
      other_world_reported = true;
    }
    return true;
  }

  void handle(const msg::SensorStep& incoming, const fdds::SampleInfo& info) {
    std::unique_lock lock(mutex);
    if (link_steps) return;  // this run's world steps this agent over the local link
    if (from_other_world_locked(info.publication_handle, incoming.step(), incoming.end_of_run())) return;
    const auto arrival = arrival_locked(incoming.end_of_run(), incoming.step());
    if (arrival == Arrival::Ignore) return;
    if (arrival == Arrival::Repeat) {
      command_writer->write(&answer);  // the world re-sent a step: same answer
      return;
    }
    auto bundle = dds::from_wire(incoming);
    // A sample read in place may have been overwritten meanwhile; the world will re-send it.
    if (!sensor_reader->is_sample_valid(&incoming, &info) || !step_locked(bundle)) return;
    try {
      dds::to_wire(plain_answer, answer);
    } catch (const std::exception& e) {
      fail_locked(std::string("controller failed: ") + e.what());
      return;
    }
    command_writer->write(&answer);
  }


  SimLinkOptions options;
  StepFunction step_fn;
  std::shared_ptr<spdlog::logger> log;
  fdds::DataWriter* command_writer = nullptr;
  fdds::DataWriter* status_writer = nullptr;
  fdds::DataReader* sensor_reader = nullptr;
  msg::CommandStep answer;
  protocol::Command plain_answer;
  protocol::LinkEnds link;  // the world's local link, if it has one here
  std::atomic<bool> link_stop{false}, link_done{false};  // ~Impl ends link_loop's wait
  std::thread link_thread;
  std::vector<std::uint8_t> link_out;
  bool link_steps = false;  // the world steps this agent over the link

  std::mutex mutex;
  std::condition_variable cv;
  std::int64_t last_step = -1;
  std::int64_t steps = 0;
  bool heard_world = false;
  bool world_seen = false;  // a world's writer of this agent's steps matched
  bool finished = false;
  bool world_lost = false;
  std::optional<fdds::InstanceHandle_t> world_writer;  // of this agent's steps, from the first step heard
  bool other_world_reported = false;
  bool closing = false;  // being replaced by a new participant (rejoin)
  bool outcome_error = false;
  std::string error_message;
  Clock::time_point last_heard = Clock::now();
  // Last, so destroyed first: deleting its reader waits out a callback in progress, which uses
  // the members above.
  dds::Participant participant;
};

DdsSimLink::DdsSimLink(const SimLinkOptions& options, StepFunction step, std::shared_ptr<spdlog::logger> log)
    : options_(options), step_(std::move(step)), log_(std::move(log)),
      impl_(std::make_unique<Impl>(options_, step_, log_)) {}

DdsSimLink::~DdsSimLink() = default;

std::int64_t DdsSimLink::steps_done() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->steps;
}

std::string DdsSimLink::error_message() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->error_message;
}

WorldHeard DdsSimLink::world_heard() const {
  std::lock_guard lock(impl_->mutex);
  if (impl_->other_world_reported) return WorldHeard::OtherRunOnly;
  return impl_->world_seen ? WorldHeard::MatchedOnly : WorldHeard::Nothing;
}

LinkOutcome DdsSimLink::run(const std::atomic<bool>& stop) {
  const auto start = Clock::now();
  auto joined = start;
  auto announced = start;
  bool ready_said = false;
  for (;;) {
    auto& m = *impl_;
    std::unique_lock lock(m.mutex);
    // With a local link to try, READY waits for the world's participant: the link is said hello
    // to first, so that the world, seeing READY, knows this agent's way (local_link_server.hpp).
    if (!ready_said && (!options_.local_link || m.world_seen)) {
      lock.unlock();
      m.try_local_link();
      m.announce(msg::AGENT_READY);
      ready_said = true;
      announced = Clock::now();
      lock.lock();
    }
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
    if (m.world_lost) return LinkOutcome::WorldLost;
    const double since = std::chrono::duration<double>(Clock::now() - (m.heard_world ? m.last_heard : start)).count();
    if (!m.heard_world && since > m.options.wait_world_s) return LinkOutcome::NoWorld;
    if (m.heard_world && since > m.options.world_silent_s) return LinkOutcome::WorldSilent;
    if (ready_said && !m.heard_world && Clock::now() - announced > std::chrono::seconds(1)) {
      // Again, until the world answers: a swarm of a hundred starting at once showed one READY in
      // a hundred never reaching a world that had matched its writer.
      announced = Clock::now();
      lock.unlock();
      m.announce(msg::AGENT_READY);
      lock.lock();
    }
    if (m.heard_world || std::chrono::duration<double>(Clock::now() - joined).count() <= options_.rejoin_after_s) {
      continue;
    }
    // Fast DDS holds the reader's lock while it calls on_data_available, which takes `mutex`:
    // asking the reader anything with `mutex` held could deadlock.
    lock.unlock();
    const bool matched = m.matched_both_ways();
    lock.lock();
    if (matched || m.heard_world) continue;
    m.closing = true;  // from here on no step reaches the controller through this participant
    lock.unlock();
    log_->warn("no world matched both ways in {} s (none yet, or discovery or a DDS-Security handshake stalled): "
               "joining again with a new DDS participant", options_.rejoin_after_s);
    impl_.reset();
    impl_ = std::make_unique<Impl>(options_, step_, log_);
    ready_said = false;
    joined = Clock::now();
  }
}

}  // namespace swarmsweep::agent
