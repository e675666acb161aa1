// command_injector: an impostor for the security tests. It announces itself as agent --as (status
// READY) and answers each of that agent's sensor steps with a command of its own (full speed,
// spinning) on that agent's command topic. Without DDS Security the world takes it for the agent;
// with security, a participant without that agent's certificate must get nowhere.
// Exit: 0 at the end of the run or after --seconds (prints what it saw and sent), 1 when DDS
// refuses it a writer or reader.
#include "swarmsweep.h"
#include "swarmsweep/config/app.hpp"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <iostream>
#include <thread>

using namespace swarmsweep;
namespace sdds = swarmsweep::dds;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

int main(int argc, char** argv) {
  return config::run_main("command_injector", [&] {
    CLI::App app{"Test attacker: answers one agent's sensor steps with forged commands on that agent's topic."};
    int domain = 0, as = 0, claim = -1;
    double seconds = 10;
    app.add_option("--domain", domain, "DDS domain")->transform(config::whole_number_in(0, 232));
    app.add_option("--as", as, "the agent whose command topic is written")->required()->transform(config::whole_number_in(0, 999));
    app.add_option("--claim", claim, "agent_id written in the payload (default: --as)")->transform(config::whole_number_in(0, 999));
    app.add_option("--seconds", seconds, "how long to keep trying")->check(config::positive_number());
    std::string approach = "rb";
    app.add_option("--approach", approach, "the approach announced in the status (the world checks it)");
    config::ProcessOptions process;
    process.add_to(app, true);
    if (const auto code = config::parse_command_line(app, argc, argv, "command_injector")) return *code;
    if (claim < 0) claim = as;
    auto log = config::setup_logging("injector", process.log_file, process.log_level);
    sdds::load_profiles(process.dds_profile);
    sdds::Participant p(domain, "swarmsweep-injector");
    auto* writer = p.writer(p.topic<msg::CommandStepPubSubType>(sdds::topics::commands(as)), sdds::lockstep_writer_qos());
    auto* status_writer = p.writer(p.topic<msg::AgentStatusPubSubType>(sdds::topics::agent_status(as)), sdds::state_writer_qos());
    msg::AgentStatus status;
    status.agent_id(claim);
    status.state(msg::AGENT_READY);
    status.approach(approach);
    status.backend("impostor");
    status.host("impostor");
    status_writer->write(&status);
    auto* reader = p.reader(p.topic<msg::SensorStepPubSubType>(sdds::topics::sensors(as)), sdds::lockstep_reader_qos(1));
    msg::CommandStep forged;
    forged.agent_id(claim);
    forged.body_vx(3.0);
    forged.yaw_rate(1.5);
    forged.altitude(1.5);
    std::int64_t steps_seen = 0, sent = 0;
    int max_matched = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    msg::SensorStep step;
    fdds::SampleInfo info;
    const auto& stop = config::install_stop_handler();
    bool run_over = false;
    while (std::chrono::steady_clock::now() < end && !stop && !run_over) {
      while (reader->take_next_sample(&step, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (step.end_of_run()) {
          run_over = true;
          break;
        }
        ++steps_seen;
        forged.step(step.step());
        writer->write(&forged);
        ++sent;
      }
      fdds::PublicationMatchedStatus matched;
      writer->get_publication_matched_status(matched);
      max_matched = std::max(max_matched, matched.current_count);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    std::cout << "steps_seen " << steps_seen << " commands_sent " << sent << " max_matched_readers " << max_matched
              << "\n";
    return 0;
  });
}
