#include "swarmsweep/dds/dds_setup.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/types/TypesBase.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace swarmsweep::dds {

using eprosima::fastrtps::types::ReturnCode_t;

std::string topics::sensors(int agent_id) { return "swarmsweep/sensors/" + std::to_string(agent_id); }
std::string topics::commands(int agent_id) { return "swarmsweep/commands/" + std::to_string(agent_id); }
std::string topics::agent_status(int agent_id) { return "swarmsweep/agent_status/" + std::to_string(agent_id); }
std::string topics::radio(int agent_id) { return "swarmsweep/radio/" + std::to_string(agent_id); }
std::string topics::vehicle_state(int agent_id) { return "swarmsweep/vehicle_state/" + std::to_string(agent_id); }
std::string topics::perception(int agent_id, const std::string& kind) {
  return "swarmsweep/perception/" + std::to_string(agent_id) + "/" + kind;
}
std::string topics::telemetry(int agent_id) { return "swarmsweep/telemetry/" + std::to_string(agent_id); }

namespace {
constexpr std::uint32_t kSocketBufferBytes = 4u << 20;

// Shared memory (Fast DDS's SHM transport and data sharing) is off unless
// SWARMSWEEP_DDS_SHARED_MEMORY=1. A peer killed while it holds one of their interprocess locks
// makes Fast DDS 2.9 throw boost::interprocess_exception in the survivors, from threads of its
// own where nobody can catch it: one dead agent would end the world. Loopback UDP cannot lock up.
bool shared_memory_enabled() {
  const char* v = std::getenv("SWARMSWEEP_DDS_SHARED_MEMORY");
  return v && std::string(v) == "1";
}

template <class Qos>
void sharing_policy(Qos& qos) {
  if (!shared_memory_enabled()) qos.data_sharing().off();
}

template <class Qos>
void lockstep_common(Qos& qos) {
  sharing_policy(qos);
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 2;
}

template <class Qos>
void state_common(Qos& qos) {
  sharing_policy(qos);
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
}

// Fast DDS readers default to 10 instances; a swarm has more agents than that.
void allow_instances(fdds::DataReaderQos& qos, int max_instances, int depth) {
  qos.resource_limits().max_instances = max_instances;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = max_instances * depth;
}
}  // namespace

fdds::DataWriterQos lockstep_writer_qos() {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  lockstep_common(qos);
  return qos;
}

fdds::DataReaderQos lockstep_reader_qos(int writers) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  lockstep_common(qos);
  // One unkeyed instance shared by all writers: room for a few samples from each.
  qos.history().depth = 4 * std::max(1, writers);
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = qos.history().depth;
  qos.resource_limits().max_samples = qos.history().depth;
  return qos;
}

fdds::DataWriterQos state_writer_qos() {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  state_common(qos);
  return qos;
}

fdds::DataReaderQos state_reader_qos(int max_instances) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  state_common(qos);
  allow_instances(qos, max_instances, 1);
  return qos;
}

fdds::DataWriterQos stream_writer_qos() {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  sharing_policy(qos);
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().depth = 1;
  return qos;
}

fdds::DataReaderQos stream_reader_qos() {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  sharing_policy(qos);
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().depth = 1;
  return qos;
}

void load_profiles(const std::string& xml_file) {
  std::string file = xml_file;
  if (file.empty()) {
    if (const char* env = std::getenv("SWARMSWEEP_DDS_PROFILE")) file = env;
  }
  if (file.empty()) return;
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error) || !std::ifstream(file)) {
    throw std::runtime_error("cannot read the Fast DDS profile file '" + file + "'");
  }
  // Fast DDS's own load of a bad file logs the errors and goes on with its defaults: for a
  // DDS-Security profile, that is a run without security. Parsing it here first refuses it; the
  // factory's load below then finds it parsed already.
  if (eprosima::fastrtps::xmlparser::XMLProfileManager::loadXMLFile(file) != eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK) {
    throw std::runtime_error("the Fast DDS profile file '" + file + "' is not valid (its errors are above)");
  }
  // Only the factory's own first load applies a file's default profile (is_default_profile) to
  // new participants; a later load_XML_profiles_file() does not. So hand it the file that way,
  // before anything else has created the factory.
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", file.c_str(), 1);
  if (fdds::DomainParticipantFactory::get_instance()->load_profiles() != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot load the Fast DDS profile file '" + file + "'");
  }
}

namespace {
bool has_security(const fdds::DomainParticipantQos& qos) {
  for (const auto& p : qos.properties().properties()) {
    if (p.name().rfind("dds.sec.", 0) == 0) return true;
  }
  return false;
}
}  // namespace

bool default_profile_secured() {
  return has_security(fdds::DomainParticipantFactory::get_instance()->get_default_participant_qos());
}

Participant::Participant(int domain, const std::string& name, double lease_s, int participant_id) {
  if (domain < 0 || domain > 232) {
    throw std::invalid_argument("DDS domain " + std::to_string(domain) + " is outside 0..232");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(name);
  if (lease_s > 0) {
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.leaseDuration = eprosima::fastrtps::Duration_t(lease_s);
    // Several announcements per lease, so that one late under load does not drop the participant.
    discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(lease_s / 6);
  }
  // A profile file that names its own transports (udp_only.xml, a discovery server's) keeps them.
  auto& transport = qos.transport();
  // The OS default (about 200 KB) overflowed when a hundred agents announced themselves at once:
  // thousands of discovery datagrams dropped, each costing a heartbeat period to repair. Linux caps
  // the request at net.core.rmem_max / wmem_max.
  if (transport.listen_socket_buffer_size == 0) transport.listen_socket_buffer_size = kSocketBufferBytes;
  if (transport.send_socket_buffer_size == 0) transport.send_socket_buffer_size = kSocketBufferBytes;
  if (!shared_memory_enabled() && transport.use_builtin_transports && transport.user_transports.empty()) {
    transport.use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->receiveBufferSize = kSocketBufferBytes;
    udp->sendBufferSize = kSocketBufferBytes;
    transport.user_transports.push_back(udp);
  }
  // Fast DDS 2.9 identifies a participant by its process and participant id. When one with a fixed
  // id fails to enable (another participant has its ports), deleting it also finds, by that
  // identity, a participant of this process that got the same id automatically, and deletes that
  // one's insides instead (found in link_tests run as one process: a world that vanished, then a
  // crash). A process with one participant per domain (an agent, the world) never meets it; a
  // process with several takes whatever id is free.
  if (participant_id >= 0 && factory->lookup_participants(domain).empty()) {
    qos.wire_protocol().participant_id = participant_id;
    participant_ = factory->create_participant(domain, qos);
    qos.wire_protocol().participant_id = -1;
  }
  if (!participant_) participant_ = factory->create_participant(domain, qos);
  if (!participant_) {
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain) +
                             (has_security(qos) ? " (DDS Security refused its identity, permissions or governance: check the "
                                        "files its profile names, and that they are signed by the CA)"
                                      : ""));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create a DDS publisher/subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

void Participant::register_type(fdds::TopicDataType* type) {
  fdds::TypeSupport support(type);
  support.register_type(participant_);
  types_.emplace(support.get_type_name(), support);
}

fdds::Topic* Participant::topic(const std::string& name, const std::string& type_name) {
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create DDS topic '" + name + "'");
  topics_.emplace(name, t);
  return t;
}

fdds::DataWriter* Participant::writer(fdds::Topic* topic, const fdds::DataWriterQos& qos) {
  fdds::DataWriter* w = publisher_->create_datawriter(topic, qos);
  if (!w) throw std::runtime_error("cannot create a DDS writer on '" + topic->get_name() + "'");
  return w;
}

void Participant::delete_writer(fdds::DataWriter* writer) { publisher_->delete_datawriter(writer); }

fdds::DataReader* Participant::reader(fdds::Topic* topic, const fdds::DataReaderQos& qos) {
  fdds::DataReader* r = subscriber_->create_datareader(topic, qos);
  if (!r) throw std::runtime_error("cannot create a DDS reader on '" + topic->get_name() + "'");
  return r;
}

}  // namespace swarmsweep::dds
