#include "swarmsweep/controllers/sons_message.hpp"

#include <cstring>

namespace swarmsweep::controllers {
namespace {
template <class T>
void put(hal::Payload& out, T value) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.insert(out.end(), bytes, bytes + sizeof(T));
}
template <class T>
bool get(const hal::Payload& in, std::size_t& at, T& value) {
  if (at + sizeof(T) > in.size()) return false;
  std::memcpy(&value, in.data() + at, sizeof(T));
  at += sizeof(T);
  return true;
}
}  // namespace

hal::Payload SonsMessage::encode() const {
  hal::Payload out;
  encode(out);
  return out;
}

void SonsMessage::encode(hal::Payload& out) const {
  out.clear();
  put(out, kKind);
  put(out, node);
  put(out, parent);
  put(out, sons_rank);
  put(out, brain);
  put(out, vx);
  put(out, vy);
  put(out, yaw_rate);
  put(out, flags);
  put(out, subtree_count);
  const auto n = static_cast<std::uint8_t>(std::min(assignments.size(), kMaxAssignments));
  put(out, n);
  for (std::size_t i = 0; i < n; ++i) {
    put(out, assignments[i].first);
    put(out, assignments[i].second);
  }
}

std::optional<SonsMessage> SonsMessage::decode(const hal::Payload& in) {
  SonsMessage m;
  if (!decode(in, m)) return std::nullopt;
  return m;
}

bool SonsMessage::decode(const hal::Payload& in, SonsMessage& m) {
  m.assignments.clear();
  std::size_t at = 0;
  std::uint8_t kind = 0, n = 0;
  if (!get(in, at, kind) || kind != kKind) return false;
  if (!get(in, at, m.node) || !get(in, at, m.parent) || !get(in, at, m.sons_rank) || !get(in, at, m.brain) ||
      !get(in, at, m.vx) || !get(in, at, m.vy) || !get(in, at, m.yaw_rate) || !get(in, at, m.flags) ||
      !get(in, at, m.subtree_count) || !get(in, at, n)) {
    return false;
  }
  for (std::uint8_t i = 0; i < n; ++i) {
    std::pair<std::int16_t, std::int8_t> a;
    if (!get(in, at, a.first) || !get(in, at, a.second)) return false;
    m.assignments.push_back(a);
  }
  return true;
}

}  // namespace swarmsweep::controllers
