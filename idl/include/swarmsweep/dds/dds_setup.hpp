// Topic names, QoS and a participant wrapper shared by the world, the agents and the monitor.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <memory>
#include <string>

namespace swarmsweep::dds {

namespace fdds = eprosima::fastdds::dds;

// One topic per agent for everything an agent publishes, so that DDS permissions (which name
// topics) can let agent N's certificate publish agent N's topics and no other agent's.
namespace topics {
std::string sensors(int agent_id);       // world -> agent
std::string commands(int agent_id);      // agent -> world
std::string agent_status(int agent_id);  // agent -> world
std::string radio(int agent_id);         // agent -> every agent (real backend)
std::string vehicle_state(int agent_id); // agent -> monitors (real backend)
// Perception process (or, with real vehicles in the loop, the world) -> agent:
// kind boundary | obstacles | neighbours, and from the world only radio | pheromone.
std::string perception(int agent_id, const std::string& kind);
std::string telemetry(int agent_id);     // real vehicle's agent -> world (hardware in the loop)
inline constexpr const char* kProgress = "swarmsweep/progress";
inline constexpr const char* kResult = "swarmsweep/result";
inline constexpr const char* kMonitorAck = "swarmsweep/monitor_ack";
// Every world simulator both writes and reads it (nothing is sent): worlds on one domain see each other.
inline constexpr const char* kWorlds = "swarmsweep/worlds";
inline constexpr const char* kViewHeader = "swarmsweep/view/header";
inline constexpr const char* kViewState = "swarmsweep/view/state";
inline constexpr const char* kViewHeatmap = "swarmsweep/view/heatmap";
}  // namespace topics

// Lockstep data: best effort (the world re-sends a step that got no answer), volatile, shallow,
// unkeyed and plain (Fast DDS can then lend samples instead of copying them).
fdds::DataWriterQos lockstep_writer_qos();
fdds::DataReaderQos lockstep_reader_qos(int writers);
// State that late joiners must see: reliable, transient local, last value per instance.
fdds::DataWriterQos state_writer_qos();
fdds::DataReaderQos state_reader_qos(int max_instances);
// Frequent, disposable updates.
fdds::DataWriterQos stream_writer_qos();
fdds::DataReaderQos stream_reader_qos();

// Loads a Fast DDS XML profile file (option, else $SWARMSWEEP_DDS_PROFILE, else nothing).
// Throws std::runtime_error with a one-line reason when the file cannot be loaded.
void load_profiles(const std::string& xml_file);

// RTPS participant ids of a run's processes on one machine. Fast DDS 2.9 picks the first free id
// itself, but with a hundred agents starting at once about one in a hundred then never
// communicated, and past about a hundred and two agents none did; ids from the agent id avoid that.
inline constexpr int kWorldParticipantId = 0;
inline constexpr int kMonitorParticipantId = 1;
inline int agent_participant_id(int agent_id) { return agent_id + 2; }

// Does the default participant profile (load_profiles) turn DDS-Security on?
bool default_profile_secured();

class Participant {
 public:
  // lease_s > 0: other participants drop this one, and unmatch its endpoints, that long after
  // its process is gone (Fast DDS's default is 20 s). Fast DDS 2.9 reports a killed writer's
  // lost liveliness only then, whatever the writer's own lease (eProsima/Fast-DDS#4373).
  // participant_id >= 0: this participant's RTPS participant id (its ports), instead of the first
  // free one; if those ports are taken it falls back to the first free one.
  explicit Participant(int domain, const std::string& name, double lease_s = 0, int participant_id = -1);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Registers the type on first use; topics are created once per name.
  template <class PubSubType>
  fdds::Topic* topic(const std::string& name) {
    const std::string type_name = PubSubType().getName();
    if (!types_.count(type_name)) register_type(new PubSubType());
    return topic(name, type_name);
  }

  fdds::DataWriter* writer(fdds::Topic* topic, const fdds::DataWriterQos& qos);
  // No listener here: Fast DDS may call one before create_datareader returns, before the caller
  // has the reader's pointer. Set it with set_listener once the pointer is stored.
  fdds::DataReader* reader(fdds::Topic* topic, const fdds::DataReaderQos& qos);
  void delete_writer(fdds::DataWriter* writer);
  fdds::DomainParticipant* get() { return participant_; }

 private:
  void register_type(fdds::TopicDataType* type);
  fdds::Topic* topic(const std::string& name, const std::string& type_name);

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::TypeSupport> types_;
  std::map<std::string, fdds::Topic*> topics_;
};

}  // namespace swarmsweep::dds
