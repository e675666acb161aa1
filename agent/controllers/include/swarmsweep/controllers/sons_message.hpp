// The one radio message every SoNS node broadcasts each step (at most 48 bytes).
#pragma once

#include "swarmsweep/hal/boundary_camera.hpp"
#include "swarmsweep/hal/radio.hpp"

#include <algorithm>

#include <cstdint>
#include <cstring>
#include <optional>
#include <utility>
#include <vector>

namespace swarmsweep::controllers {

struct SonsMessage {
  static constexpr std::uint8_t kKind = 0x53;  // 'S'
  static constexpr std::size_t kFixedBytes = 25;      // kind to the assignment count
  static constexpr std::size_t kAssignmentBytes = 3;  // child id (int16), node (int8)
  static constexpr std::size_t kMaxBytes = 48;       // the radio's payload
  static constexpr std::size_t kMaxAssignments = 7;   // 25 + 3 per assignment <= 48 bytes
  static constexpr std::size_t kEdgeBytes = 4;        // distance (int16, cm), normal (uint16, 2 pi / 65536)
  static constexpr std::size_t kMaxEdges = 2;
  // Settled: the whole sub-tree. Contested: this node or one below it hears a higher-ranked SoNS.
  // The two bits above them count the edge reports (sons-arw only; 0 for the paper's methods).
  enum Flags : std::uint8_t { Go = 1, Paused = 2, Recruiting = 4, Settled = 8, Contested = 16 };
  static constexpr int kEdgeCountShift = 5;
  static constexpr std::uint8_t kEdgeCountMask = 0x60;

  std::int8_t node = -1;     // formation node held, -1 none
  std::int16_t parent = -1;  // parent's agent id, -1 none (a brain)
  std::uint32_t sons_rank = 0;  // rank of this node's brain
  std::int16_t brain = -1;      // agent id of this node's brain (rank ties)
  float vx = 0, vy = 0, yaw_rate = 0;  // this step's command, own body frame
  std::uint8_t flags = 0;
  std::uint8_t subtree_count = 1;  // nodes in this node's current sub-tree, itself included
  static constexpr std::int8_t kUnassigned = -1;  // wait for a node
  static constexpr std::int8_t kReleased = -2;    // no room below this parent: leave it
  std::vector<std::pair<std::int16_t, std::int8_t>> assignments;  // child id -> formation node
  // Arena edges this node's camera sees, in its own body frame (sons-arw: the brain keeps the whole
  // line inside with them). At most kMaxEdges; the encoder sends the count in the flags.
  std::vector<hal::BoundaryDetection> edges;
  // How many assignments fit beside `edge_count` edge reports.
  static constexpr std::size_t max_assignments(std::size_t edge_count) {
    return std::min(kMaxAssignments, (kMaxBytes - kFixedBytes - kEdgeBytes * edge_count) / kAssignmentBytes);
  }

  // The fixed part and the counts of the lists after it: all a node needs of most messages it hears.
  struct Header {
    std::int8_t node = -1;
    std::int16_t parent = -1;
    std::uint32_t sons_rank = 0;
    std::int16_t brain = -1;
    float vx = 0, vy = 0, yaw_rate = 0;
    std::uint8_t flags = 0;  // without the edge count
    std::uint8_t subtree_count = 1;
    std::uint8_t assignments = 0, edges = 0;
  };
  // The header of a well-formed SoNS message (the lengths of its lists checked as decode() does),
  // or nothing. Inline and by value, so that its fields stay in registers: every node reads every
  // neighbour's header every step, and a header read back from memory field by field stalled.
  static std::optional<Header> decode_header(const hal::Payload& payload);

  hal::Payload encode() const;
  // The same bytes into `out`, keeping its storage (a node broadcasts every step).
  void encode(hal::Payload& out) const;
  static std::optional<SonsMessage> decode(const hal::Payload& payload);
  // Decodes into `out`, keeping its assignments' storage; false (out unspecified) if not a SoNS message.
  static bool decode(const hal::Payload& payload, SonsMessage& out);
};

inline std::optional<SonsMessage::Header> SonsMessage::decode_header(const hal::Payload& in) {
  // The fixed part's length is checked once, then read field by field.
  if (in.size() < kFixedBytes || in[0] != kKind) return std::nullopt;
  Header h;
  std::size_t at = 1;
  const auto read = [&](auto& value) {
    std::memcpy(&value, in.data() + at, sizeof value);
    at += sizeof value;
  };
  read(h.node);
  read(h.parent);
  read(h.sons_rank);
  read(h.brain);
  read(h.vx);
  read(h.vy);
  read(h.yaw_rate);
  read(h.flags);
  read(h.subtree_count);
  read(h.assignments);
  h.edges = static_cast<std::uint8_t>((h.flags & kEdgeCountMask) >> kEdgeCountShift);
  h.flags &= ~kEdgeCountMask;
  if (h.edges > kMaxEdges || in.size() < kFixedBytes + h.assignments * kAssignmentBytes + h.edges * kEdgeBytes) {
    return std::nullopt;
  }
  return h;
}

}  // namespace swarmsweep::controllers
