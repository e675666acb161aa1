#include "perception_link.hpp"

#include "swarmsweep.h"
#include "swarmsweep/dds/dds_setup.hpp"
#include "swarmsweepPubSubTypes.h"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>

#include <algorithm>
#include <chrono>

namespace swarmsweep::vehicle {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

double wall_clock_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

namespace {
// Keeps the newest sample of one perception topic.
template <class Msg, class PubSub>
struct Latest {
  fdds::DataReader* reader = nullptr;
  Msg sample{};
  bool have = false;

  void open(dds::Participant& p, const std::string& topic, bool wanted) {
    if (wanted) reader = p.reader(p.topic<PubSub>(topic), dds::stream_reader_qos());
  }
  // The newest sample if it is young enough.
  const Msg* fresh(double now_s, double max_age_s, std::uint64_t& stale) {
    if (!reader) return nullptr;
    Msg m;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && (!have || m.stamp_s() >= sample.stamp_s())) {
        sample = m;
        have = true;
      }
    }
    if (!have) return nullptr;
    if (now_s - sample.stamp_s() > max_age_s) {
      ++stale;
      return nullptr;
    }
    return &sample;
  }
};

fdds::DataReaderQos radio_reader_qos() {
  auto qos = dds::stream_reader_qos();
  qos.history().depth = 64;
  return qos;
}
fdds::DataWriterQos radio_writer_qos() {
  auto qos = dds::stream_writer_qos();
  qos.history().depth = 8;
  return qos;
}
}  // namespace

struct PerceptionLink::Impl {
  int id;
  double max_age_s;
  Latest<msg::BoundaryPerception, msg::BoundaryPerceptionPubSubType> boundary;
  Latest<msg::ObstaclePerception, msg::ObstaclePerceptionPubSubType> obstacles;
  Latest<msg::NeighbourPerception, msg::NeighbourPerceptionPubSubType> neighbours;
  std::vector<std::pair<int, fdds::DataReader*>> radio_in;  // (sender, its topic's reader), in id order
  fdds::DataWriter* radio_out = nullptr;
  std::size_t radio_start = 0;
};

PerceptionLink::PerceptionLink(dds::Participant& p, int agent_id, int agents, const config::VehicleDevices& devices,
                               double max_age_s, bool radio_from_peers)
    : impl_(std::make_unique<Impl>()) {
  impl_->id = agent_id;
  impl_->max_age_s = max_age_s;
  impl_->boundary.open(p, dds::topics::perception(agent_id, "boundary"), devices.boundary_camera == "dds");
  impl_->obstacles.open(p, dds::topics::perception(agent_id, "obstacles"), devices.obstacle_sensor == "dds");
  impl_->neighbours.open(p, dds::topics::perception(agent_id, "neighbours"), devices.relative_positioning == "dds");
  if (devices.radio == "dds") {
    for (int other = 0; other < agents && radio_from_peers; ++other) {
      if (other == agent_id) continue;
      impl_->radio_in.emplace_back(other, p.reader(p.topic<msg::RadioFramePubSubType>(dds::topics::radio(other)), radio_reader_qos()));
    }
    impl_->radio_out = p.writer(p.topic<msg::RadioFramePubSubType>(dds::topics::radio(agent_id)), radio_writer_qos());
  }
}

PerceptionLink::~PerceptionLink() = default;

void PerceptionLink::fill(protocol::SensorBundle& b, double now_s) {
  auto& d = *impl_;
  if (const auto* m = d.boundary.fresh(now_s, d.max_age_s, stale_)) {
    for (std::size_t i = 0; i < std::min<std::size_t>(m->n_edges(), protocol::kMaxEdges); ++i) {
      const auto& e = m->edges()[i];
      b.edges.push_back({e.distance(), e.normal_x(), e.normal_y()});
    }
  }
  if (const auto* m = d.obstacles.fresh(now_s, d.max_age_s, stale_)) {
    for (std::size_t i = 0; i < std::min<std::size_t>(m->n_obstacles(), protocol::kMaxObstacles); ++i) {
      const auto& o = m->obstacles()[i];
      b.obstacles.push_back({o.x(), o.y(), o.z()});
    }
  }
  if (const auto* m = d.neighbours.fresh(now_s, d.max_age_s, stale_)) {
    for (std::size_t i = 0; i < std::min<std::size_t>(m->n_neighbours(), protocol::kMaxNeighbours); ++i) {
      const auto& n = m->neighbours()[i];
      protocol::NeighbourObservation o;
      o.id = n.id();
      o.position = {n.position().x(), n.position().y(), n.position().z()};
      o.yaw = n.yaw();
      b.neighbours.push_back(o);
    }
  }
  // One frame per sender per pass, starting one sender further each step, so that a full inbox
  // does not always drop the same senders.
  msg::RadioFrame f;
  fdds::SampleInfo info;
  const std::size_t senders = d.radio_in.size();
  std::vector<std::uint8_t> drained(senders, 0);
  std::size_t left = senders;
  for (std::size_t pass = 0; left > 0 && b.inbox.size() < protocol::kMaxInbox; ++pass) {
    for (std::size_t k = 0; k < senders && b.inbox.size() < protocol::kMaxInbox; ++k) {
      const std::size_t i = (d.radio_start + k) % senders;
      if (drained[i]) continue;
      auto [sender, reader] = d.radio_in[i];
      bool got = false;
      while (!got && reader->take_next_sample(&f, &info) == ReturnCode_t::RETCODE_OK) {
        // A frame claiming another sender than its topic's is forged: DDS permissions tie the
        // topic, not the payload, to a certificate.
        if (!info.valid_data || f.sender() != sender) continue;
        protocol::ReceivedMessage r;
        r.sender = f.sender();
        const std::size_t n = std::min<std::size_t>(f.length(), protocol::kRadioPayload);
        r.payload.assign(f.payload().begin(), f.payload().begin() + static_cast<std::ptrdiff_t>(n));
        b.inbox.push_back(std::move(r));
        got = true;
      }
      if (!got) drained[i] = 1, --left;
    }
  }
  if (senders) d.radio_start = (d.radio_start + 1) % senders;
}

void PerceptionLink::broadcast(const std::vector<protocol::Broadcast>& outbox, double now_s) {
  if (!impl_->radio_out) return;
  for (const auto& out : outbox) {
    msg::RadioFrame f;
    f.stamp_s(now_s);
    f.range(out.range);
    f.sender(impl_->id);
    const std::size_t n = std::min<std::size_t>(out.payload.size(), protocol::kRadioPayload);
    f.length(static_cast<std::uint16_t>(n));
    std::copy_n(out.payload.begin(), n, f.payload().begin());
    impl_->radio_out->write(&f);
  }
}

}  // namespace swarmsweep::vehicle
