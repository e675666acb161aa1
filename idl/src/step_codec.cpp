#include "swarmsweep/protocol/step_codec.hpp"

#include <cstring>
#include <string>
#include <type_traits>

namespace swarmsweep::protocol {

namespace {

// Writes into `out` sized once to the message's length (the world encodes a bundle per agent
// per step: growing the vector field by field showed in its profile).
class Writer {
 public:
  Writer(std::vector<std::uint8_t>& out, std::size_t length) : out_(out) {
    out_.resize(length);
    p_ = out_.data();
    end_ = p_ + length;
  }
  template <class T>
  void put(T value) {
    static_assert(std::is_arithmetic_v<T>);
    room(sizeof(T));
    std::memcpy(p_, &value, sizeof(T));
    p_ += sizeof(T);
  }
  // The length computed up front was the length written: else a bug here, never the peer's.
  void finish() const {
    if (p_ != end_) throw std::logic_error("step codec: a message's length was miscounted");
  }
  void put(const Vec3& v) {
    put(v.x);
    put(v.y);
    put(v.z);
  }
  void count(std::size_t n, std::size_t cap, const char* what) {
    if (n > cap) {
      throw std::length_error(std::string(what) + ": " + std::to_string(n) + " exceeds the cap of " +
                              std::to_string(cap));
    }
    put(static_cast<std::uint16_t>(n));
  }
  void payload(const RadioPayload& p) {
    count(p.size(), kRadioPayload, "radio payload bytes");
    room(p.size());
    if (!p.empty()) std::memcpy(p_, p.data(), p.size());
    p_ += p.size();
  }

 private:
  void room(std::size_t n) const {
    if (static_cast<std::size_t>(end_ - p_) < n) throw std::logic_error("step codec: a message's length was miscounted");
  }
  std::vector<std::uint8_t>& out_;
  std::uint8_t* p_;
  std::uint8_t* end_;
};

constexpr std::size_t kVec = 3 * sizeof(double);
constexpr std::size_t kCount = sizeof(std::uint16_t);
constexpr std::size_t kSensorsFixed = 1 + 4 + 8 + 3 * 8 + kVec + 2 * 8 + 4 * kCount + 2 + 3 * 8;
constexpr std::size_t kEdge = 3 * sizeof(double);
constexpr std::size_t kNeighbour = 4 + kVec + 8;
constexpr std::size_t kMessageFixed = 4 + 1 + kVec + kCount;
constexpr std::size_t kAnswerFixed = 1 + 4 + 8 + 4 * 8 + 1 + kCount + 4;
constexpr std::size_t kBroadcastFixed = 8 + kCount;

// Counts over the caps are caught by Writer::count, after this has sized the buffer.
std::size_t sensors_length(const SensorBundle& b) {
  std::size_t n = kSensorsFixed + b.edges.size() * kEdge + b.obstacles.size() * kVec + b.neighbours.size() * kNeighbour;
  for (const auto& m : b.inbox) n += kMessageFixed + m.payload.size();
  return n;
}

std::size_t answer_length(const Command& c) {
  std::size_t n = kAnswerFixed;
  for (const auto& b : c.outbox) n += kBroadcastFixed + b.payload.size();
  return n;
}

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size, StepMessage expected) : p_(data), end_(data + size) {
    if (kind_of(data, size) != expected) throw MalformedStep("a step message of another kind");
    ++p_;
  }
  template <class T>
  T get() {
    static_assert(std::is_arithmetic_v<T>);
    need(sizeof(T));
    T value;
    std::memcpy(&value, p_, sizeof(T));
    p_ += sizeof(T);
    return value;
  }
  bool flag() { return get<std::uint8_t>() != 0; }
  void get(Vec3& v) {
    v.x = get<double>();
    v.y = get<double>();
    v.z = get<double>();
  }
  std::size_t count(std::size_t cap, const char* what) {
    const std::size_t n = get<std::uint16_t>();
    if (n > cap) throw MalformedStep(std::string(what) + " over the cap");
    return n;
  }
  void payload(RadioPayload& p) {
    const std::size_t n = count(kRadioPayload, "radio payload bytes");
    need(n);
    p.assign(p_, p_ + n);
    p_ += n;
  }
  void finish() const {
    if (p_ != end_) throw MalformedStep("trailing bytes after a step message");
  }

 private:
  void need(std::size_t n) const {
    if (static_cast<std::size_t>(end_ - p_) < n) throw MalformedStep("a truncated step message");
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

}  // namespace

void encode_hello(std::int32_t agent_id, std::vector<std::uint8_t>& out) {
  Writer w(out, 1 + sizeof agent_id);
  w.put(static_cast<std::uint8_t>(StepMessage::Hello));
  w.put(agent_id);
  w.finish();
}

void encode_sensors(const SensorBundle& b, std::vector<std::uint8_t>& out) {
  Writer w(out, sensors_length(b));
  w.put(static_cast<std::uint8_t>(StepMessage::Sensors));
  w.put(b.agent_id);
  w.put(b.step);
  w.put(b.time_s);
  w.put(b.period_s);
  w.put(b.altitude);
  w.put(b.body_velocity);
  w.put(b.yaw);
  w.put(b.yaw_rate);
  w.count(b.edges.size(), kMaxEdges, "boundary detections");
  for (const auto& e : b.edges) {
    w.put(e.distance);
    w.put(e.normal_x);
    w.put(e.normal_y);
  }
  w.count(b.obstacles.size(), kMaxObstacles, "obstacles");
  for (const auto& o : b.obstacles) w.put(o);
  w.count(b.neighbours.size(), kMaxNeighbours, "neighbours");
  for (const auto& n : b.neighbours) {
    w.put(n.id);
    w.put(n.position);
    w.put(n.yaw);
  }
  w.count(b.inbox.size(), kMaxInbox, "inbox messages");
  for (const auto& m : b.inbox) {
    w.put(m.sender);
    w.put(static_cast<std::uint8_t>(m.has_position));
    w.put(m.position);
    w.payload(m.payload);
  }
  w.put(static_cast<std::uint8_t>(b.sender_positions));
  w.put(static_cast<std::uint8_t>(b.pheromone.available));
  w.put(b.pheromone.ahead);
  w.put(b.pheromone.left);
  w.put(b.pheromone.right);
  w.finish();
}

void encode_end_of_run(std::vector<std::uint8_t>& out) {
  Writer w(out, 1);
  w.put(static_cast<std::uint8_t>(StepMessage::EndOfRun));
  w.finish();
}

void encode_answer(const Command& c, std::vector<std::uint8_t>& out) {
  Writer w(out, answer_length(c));
  w.put(static_cast<std::uint8_t>(StepMessage::Answer));
  w.put(c.agent_id);
  w.put(c.step);
  w.put(c.body_vx);
  w.put(c.body_vy);
  w.put(c.yaw_rate);
  w.put(c.altitude);
  w.put(static_cast<std::uint8_t>(c.sampling));
  w.count(c.outbox.size(), kMaxOutbox, "broadcasts");
  for (const auto& b : c.outbox) {
    w.put(b.range);
    w.payload(b.payload);
  }
  w.put(c.parent);
  w.finish();
}

StepMessage kind_of(const std::uint8_t* data, std::size_t size) {
  if (size == 0) throw MalformedStep("an empty step message");
  const auto k = data[0];
  if (k < 1 || k > 4) throw MalformedStep("an unknown step message kind " + std::to_string(k));
  return static_cast<StepMessage>(k);
}

std::int32_t decode_hello(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size, StepMessage::Hello);
  const auto id = r.get<std::int32_t>();
  r.finish();
  return id;
}

void decode_sensors(const std::uint8_t* data, std::size_t size, SensorBundle& b) {
  Reader r(data, size, StepMessage::Sensors);
  b.agent_id = r.get<std::int32_t>();
  b.step = r.get<std::int64_t>();
  b.time_s = r.get<double>();
  b.period_s = r.get<double>();
  b.altitude = r.get<double>();
  r.get(b.body_velocity);
  b.yaw = r.get<double>();
  b.yaw_rate = r.get<double>();
  b.edges.resize(r.count(kMaxEdges, "boundary detections"));
  for (auto& e : b.edges) {
    e.distance = r.get<double>();
    e.normal_x = r.get<double>();
    e.normal_y = r.get<double>();
  }
  b.obstacles.resize(r.count(kMaxObstacles, "obstacles"));
  for (auto& o : b.obstacles) r.get(o);
  b.neighbours.resize(r.count(kMaxNeighbours, "neighbours"));
  for (auto& n : b.neighbours) {
    n.id = r.get<std::int32_t>();
    r.get(n.position);
    n.yaw = r.get<double>();
  }
  b.inbox.resize(r.count(kMaxInbox, "inbox messages"));
  for (auto& m : b.inbox) {
    m.sender = r.get<std::int32_t>();
    m.has_position = r.flag();
    r.get(m.position);
    r.payload(m.payload);
  }
  b.sender_positions = r.flag();
  b.pheromone.available = r.flag();
  b.pheromone.ahead = r.get<double>();
  b.pheromone.left = r.get<double>();
  b.pheromone.right = r.get<double>();
  r.finish();
}

void decode_answer(const std::uint8_t* data, std::size_t size, Command& c) {
  Reader r(data, size, StepMessage::Answer);
  c.agent_id = r.get<std::int32_t>();
  c.step = r.get<std::int64_t>();
  c.body_vx = r.get<double>();
  c.body_vy = r.get<double>();
  c.yaw_rate = r.get<double>();
  c.altitude = r.get<double>();
  c.sampling = r.flag();
  c.outbox.resize(r.count(kMaxOutbox, "broadcasts"));
  for (auto& b : c.outbox) {
    b.range = r.get<double>();
    r.payload(b.payload);
  }
  c.parent = r.get<std::int32_t>();
  r.finish();
}

std::size_t max_step_message_bytes() {
  return kSensorsFixed + kMaxEdges * kEdge + kMaxObstacles * kVec + kMaxNeighbours * kNeighbour +
         kMaxInbox * (kMessageFixed + kRadioPayload);
}

}  // namespace swarmsweep::protocol
