#include "swarmsweep/dds/convert.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace swarmsweep::dds {
namespace p = protocol;

static_assert(p::kMaxEdges == SWARMSWEEP_MAX_EDGES);
static_assert(p::kMaxObstacles == SWARMSWEEP_MAX_OBSTACLES);
static_assert(p::kMaxNeighbours == SWARMSWEEP_MAX_NEIGHBOURS);
static_assert(p::kMaxInbox == SWARMSWEEP_MAX_INBOX);
static_assert(p::kMaxOutbox == SWARMSWEEP_MAX_OUTBOX);
static_assert(p::kRadioPayload == SWARMSWEEP_RADIO_PAYLOAD);

namespace {

void check_cap(std::size_t n, std::size_t cap, const char* what) {
  if (n > cap) {
    throw std::length_error(std::string(what) + ": " + std::to_string(n) + " exceeds the cap of " +
                            std::to_string(cap));
  }
}

msg::Vec3 wire(const p::Vec3& v) {
  msg::Vec3 w;
  w.x(v.x);
  w.y(v.y);
  w.z(v.z);
  return w;
}

p::Vec3 plain(const msg::Vec3& w) { return {w.x(), w.y(), w.z()}; }

template <class Array>
void copy_payload(const p::RadioPayload& in, Array& out, unsigned short& length) {
  check_cap(in.size(), p::kRadioPayload, "radio payload bytes");
  std::copy(in.begin(), in.end(), out.begin());
  std::fill(out.begin() + static_cast<long>(in.size()), out.end(), 0);
  length = static_cast<unsigned short>(in.size());
}

template <class Array>
p::RadioPayload payload_of(const Array& in, unsigned short length) {
  const auto n = std::min<std::size_t>(length, p::kRadioPayload);
  return p::RadioPayload(in.begin(), in.begin() + static_cast<long>(n));
}

void edge_wire(const p::EdgeDetection& in, msg::EdgeDetection& e) {
  e.distance(in.distance);
  e.normal_x(in.normal_x);
  e.normal_y(in.normal_y);
}

void neighbour_wire(const p::NeighbourObservation& in, msg::NeighbourObservation& n) {
  n.id(in.id);
  n.position(wire(in.position));
  n.yaw(in.yaw);
}

void message_wire(const p::ReceivedMessage& src, msg::ReceivedMessage& m) {
  m.sender(src.sender);
  m.has_position(src.has_position);
  m.position(wire(src.position));
  unsigned short length = 0;
  copy_payload(src.payload, m.payload(), length);
  m.length(length);
}

p::ReceivedMessage message_plain(const msg::ReceivedMessage& m) {
  return {m.sender(), m.has_position(), plain(m.position()), payload_of(m.payload(), m.length())};
}

}  // namespace

void to_wire(const p::SensorBundle& in, msg::SensorStep& out) {
  check_cap(in.edges.size(), p::kMaxEdges, "boundary detections");
  check_cap(in.obstacles.size(), p::kMaxObstacles, "obstacles");
  check_cap(in.neighbours.size(), p::kMaxNeighbours, "neighbours");
  check_cap(in.inbox.size(), p::kMaxInbox, "received messages");
  out.agent_id(in.agent_id);
  out.step(in.step);
  out.time_s(in.time_s);
  out.period_s(in.period_s);
  out.altitude(in.altitude);
  out.body_velocity(wire(in.body_velocity));
  out.yaw(in.yaw);
  out.yaw_rate(in.yaw_rate);
  out.pheromone_available(in.pheromone.available);
  out.pheromone_ahead(in.pheromone.ahead);
  out.pheromone_left(in.pheromone.left);
  out.pheromone_right(in.pheromone.right);
  out.sender_positions(in.sender_positions);
  out.end_of_run(false);
  out.n_edges(static_cast<unsigned short>(in.edges.size()));
  for (std::size_t i = 0; i < in.edges.size(); ++i) edge_wire(in.edges[i], out.edges()[i]);
  out.n_obstacles(static_cast<unsigned short>(in.obstacles.size()));
  for (std::size_t i = 0; i < in.obstacles.size(); ++i) out.obstacles()[i] = wire(in.obstacles[i]);
  out.n_neighbours(static_cast<unsigned short>(in.neighbours.size()));
  for (std::size_t i = 0; i < in.neighbours.size(); ++i) neighbour_wire(in.neighbours[i], out.neighbours()[i]);
  out.n_inbox(static_cast<unsigned short>(in.inbox.size()));
  for (std::size_t i = 0; i < in.inbox.size(); ++i) message_wire(in.inbox[i], out.inbox()[i]);
}

p::SensorBundle from_wire(const msg::SensorStep& in) {
  p::SensorBundle out;
  out.agent_id = in.agent_id();
  out.step = in.step();
  out.time_s = in.time_s();
  out.period_s = in.period_s();
  out.altitude = in.altitude();
  out.body_velocity = plain(in.body_velocity());
  out.yaw = in.yaw();
  out.yaw_rate = in.yaw_rate();
  out.pheromone = {in.pheromone_available(), in.pheromone_ahead(), in.pheromone_left(),
                   in.pheromone_right()};
  out.sender_positions = in.sender_positions();
  const auto n_edges = std::min<std::size_t>(in.n_edges(), p::kMaxEdges);
  for (std::size_t i = 0; i < n_edges; ++i) {
    const auto& e = in.edges()[i];
    out.edges.push_back({e.distance(), e.normal_x(), e.normal_y()});
  }
  const auto n_obstacles = std::min<std::size_t>(in.n_obstacles(), p::kMaxObstacles);
  for (std::size_t i = 0; i < n_obstacles; ++i) out.obstacles.push_back(plain(in.obstacles()[i]));
  const auto n_neighbours = std::min<std::size_t>(in.n_neighbours(), p::kMaxNeighbours);
  for (std::size_t i = 0; i < n_neighbours; ++i) {
    const auto& n = in.neighbours()[i];
    out.neighbours.push_back({n.id(), plain(n.position()), n.yaw()});
  }
  const auto n_inbox = std::min<std::size_t>(in.n_inbox(), p::kMaxInbox);
  for (std::size_t i = 0; i < n_inbox; ++i) out.inbox.push_back(message_plain(in.inbox()[i]));
  return out;
}

void to_perception(const p::SensorBundle& in, double stamp_s, PerceptionSamples& out) {
  check_cap(in.edges.size(), p::kMaxEdges, "boundary detections");
  check_cap(in.obstacles.size(), p::kMaxObstacles, "obstacles");
  check_cap(in.neighbours.size(), p::kMaxNeighbours, "neighbours");
  check_cap(in.inbox.size(), p::kMaxInbox, "received messages");
  auto& b = out.boundary;
  b.stamp_s(stamp_s);
  b.agent_id(in.agent_id);
  b.n_edges(static_cast<unsigned short>(in.edges.size()));
  for (std::size_t i = 0; i < in.edges.size(); ++i) edge_wire(in.edges[i], b.edges()[i]);
  auto& o = out.obstacles;
  o.stamp_s(stamp_s);
  o.agent_id(in.agent_id);
  o.n_obstacles(static_cast<unsigned short>(in.obstacles.size()));
  for (std::size_t i = 0; i < in.obstacles.size(); ++i) o.obstacles()[i] = wire(in.obstacles[i]);
  auto& n = out.neighbours;
  n.stamp_s(stamp_s);
  n.agent_id(in.agent_id);
  n.n_neighbours(static_cast<unsigned short>(in.neighbours.size()));
  for (std::size_t i = 0; i < in.neighbours.size(); ++i) neighbour_wire(in.neighbours[i], n.neighbours()[i]);
  auto& r = out.radio;
  r.stamp_s(stamp_s);
  r.agent_id(in.agent_id);
  r.step(in.step);
  r.n_inbox(static_cast<unsigned short>(in.inbox.size()));
  for (std::size_t i = 0; i < in.inbox.size(); ++i) message_wire(in.inbox[i], r.inbox()[i]);
  auto& ph = out.pheromone;
  ph.stamp_s(stamp_s);
  ph.agent_id(in.agent_id);
  ph.available(in.pheromone.available);
  ph.ahead(in.pheromone.ahead);
  ph.left(in.pheromone.left);
  ph.right(in.pheromone.right);
}

std::vector<p::ReceivedMessage> inbox_of(const msg::RadioInbox& in) {
  std::vector<p::ReceivedMessage> out;
  const auto n = std::min<std::size_t>(in.n_inbox(), p::kMaxInbox);
  for (std::size_t i = 0; i < n; ++i) out.push_back(message_plain(in.inbox()[i]));
  return out;
}

void to_wire(const p::Command& in, msg::CommandStep& out) {
  check_cap(in.outbox.size(), p::kMaxOutbox, "broadcasts per step");
  out.agent_id(in.agent_id);
  out.step(in.step);
  out.body_vx(in.body_vx);
  out.body_vy(in.body_vy);
  out.yaw_rate(in.yaw_rate);
  out.altitude(in.altitude);
  out.sampling(in.sampling);
  out.parent(in.parent);
  out.n_outbox(static_cast<unsigned short>(in.outbox.size()));
  for (std::size_t i = 0; i < in.outbox.size(); ++i) {
    auto& b = out.outbox()[i];
    b.range(in.outbox[i].range);
    unsigned short length = 0;
    copy_payload(in.outbox[i].payload, b.payload(), length);
    b.length(length);
  }
}

p::Command from_wire(const msg::CommandStep& in) {
  p::Command out;
  out.agent_id = in.agent_id();
  out.step = in.step();
  out.body_vx = in.body_vx();
  out.body_vy = in.body_vy();
  out.yaw_rate = in.yaw_rate();
  out.altitude = in.altitude();
  out.sampling = in.sampling();
  out.parent = in.parent();
  const auto n = std::min<std::size_t>(in.n_outbox(), p::kMaxOutbox);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& b = in.outbox()[i];
    out.outbox.push_back({b.range(), payload_of(b.payload(), b.length())});
  }
  return out;
}

}  // namespace swarmsweep::dds
