#include "swarmsweep/controllers/sons_message.hpp"

#include <cmath>
#include <cstring>

namespace swarmsweep::controllers {
namespace {
// Fields go into a buffer on the stack, and the payload is assigned once (every node encodes every step).
struct Writer {
  std::uint8_t bytes[SonsMessage::kFixedBytes + SonsMessage::kMaxAssignments * SonsMessage::kAssignmentBytes +
                     SonsMessage::kMaxEdges * SonsMessage::kEdgeBytes];
  std::size_t size = 0;
  template <class T>
  void put(T value) {
    std::memcpy(bytes + size, &value, sizeof(T));
    size += sizeof(T);
  }
};
}  // namespace

hal::Payload SonsMessage::encode() const {
  hal::Payload out;
  encode(out);
  return out;
}

void SonsMessage::encode(hal::Payload& out) const {
  Writer w;
  w.put(kKind);
  w.put(node);
  w.put(parent);
  w.put(sons_rank);
  w.put(brain);
  w.put(vx);
  w.put(vy);
  w.put(yaw_rate);
  const std::size_t e = std::min(edges.size(), kMaxEdges);
  w.put(static_cast<std::uint8_t>((flags & ~kEdgeCountMask) | (e << kEdgeCountShift)));
  w.put(subtree_count);
  const auto n = static_cast<std::uint8_t>(std::min(assignments.size(), max_assignments(e)));
  w.put(n);
  for (std::size_t i = 0; i < n; ++i) {
    w.put(assignments[i].first);
    w.put(assignments[i].second);
  }
  for (std::size_t i = 0; i < e; ++i) {
    const double cm = std::clamp(std::round(edges[i].distance * 100), -32767.0, 32767.0);
    const double turn = std::atan2(edges[i].inward_normal.y(), edges[i].inward_normal.x()) / (2 * M_PI);
    w.put(static_cast<std::int16_t>(cm));
    w.put(static_cast<std::uint16_t>(static_cast<std::int32_t>(std::lround(turn * 65536)) & 0xFFFF));
  }
  out.assign(w.bytes, w.bytes + w.size);
}

std::optional<SonsMessage> SonsMessage::decode(const hal::Payload& in) {
  SonsMessage m;
  if (!decode(in, m)) return std::nullopt;
  return m;
}

static_assert(SonsMessage::kFixedBytes == sizeof(SonsMessage::kKind) + sizeof(SonsMessage::Header::node) +
                                             sizeof(SonsMessage::Header::parent) + sizeof(SonsMessage::Header::sons_rank) +
                                             sizeof(SonsMessage::Header::brain) + 3 * sizeof(float) + 2 + 1);

bool SonsMessage::decode(const hal::Payload& in, SonsMessage& m) {
  m.assignments.clear();
  m.edges.clear();
  const auto h = decode_header(in);
  if (!h) return false;
  m.node = h->node;
  m.parent = h->parent;
  m.sons_rank = h->sons_rank;
  m.brain = h->brain;
  m.vx = h->vx;
  m.vy = h->vy;
  m.yaw_rate = h->yaw_rate;
  m.flags = h->flags;
  m.subtree_count = h->subtree_count;
  std::size_t at = kFixedBytes;
  const auto read = [&](auto& value) {
    std::memcpy(&value, in.data() + at, sizeof value);
    at += sizeof value;
  };
  for (std::uint8_t i = 0; i < h->assignments; ++i) {
    std::pair<std::int16_t, std::int8_t> a;
    read(a.first);
    read(a.second);
    m.assignments.push_back(a);
  }
  for (std::size_t i = 0; i < h->edges; ++i) {
    std::int16_t cm = 0;
    std::uint16_t turn = 0;
    read(cm);
    read(turn);
    const double angle = turn * (2 * M_PI / 65536);
    m.edges.push_back({cm / 100.0, {std::cos(angle), std::sin(angle)}});
  }
  return true;
}

}  // namespace swarmsweep::controllers
