// The one SoNS radio message (SPEC section 6 "SoNS": heartbeats every step over the radio, whose
// payloads are at most 48 bytes).
#include "swarmsweep/controllers/density_reduction.hpp"
#include "swarmsweep/controllers/sons_message.hpp"

#include <gtest/gtest.h>

namespace swarmsweep {
namespace {

using controllers::SonsMessage;

SonsMessage full_message() {
  SonsMessage m;
  m.node = 17;
  m.parent = 3;
  m.sons_rank = 0xFFFFFFFFu;
  m.brain = 0;
  m.vx = 1.0f;
  m.vy = -0.25f;
  m.yaw_rate = 0.1052631f;
  m.flags = SonsMessage::Go | SonsMessage::Settled;
  m.subtree_count = 25;
  for (int i = 0; i < 7; ++i) m.assignments.emplace_back(static_cast<std::int16_t>(100 + i), static_cast<std::int8_t>(i - 1));
  return m;
}

void expect_equal(const SonsMessage& a, const SonsMessage& b) {
  EXPECT_EQ(a.node, b.node);
  EXPECT_EQ(a.parent, b.parent);
  EXPECT_EQ(a.sons_rank, b.sons_rank);
  EXPECT_EQ(a.brain, b.brain);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.yaw_rate, b.yaw_rate);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.subtree_count, b.subtree_count);
  EXPECT_EQ(a.assignments, b.assignments);
}

TEST(SonsMessage, RoundTripsWithSevenAssignments) {
  const auto m = full_message();
  const auto decoded = SonsMessage::decode(m.encode());
  ASSERT_TRUE(decoded.has_value());
  expect_equal(*decoded, m);
}

TEST(SonsMessage, RoundTripsABrainsHeartbeatWithoutAssignments) {
  SonsMessage m;
  m.node = 0;
  m.parent = -1;
  m.brain = 0;
  m.sons_rank = 12345;
  m.flags = SonsMessage::Recruiting | SonsMessage::Paused;
  const auto decoded = SonsMessage::decode(m.encode());
  ASSERT_TRUE(decoded.has_value());
  expect_equal(*decoded, m);
}

TEST(SonsMessage, AtMostFortyEightBytesWithSevenAssignments) {
  EXPECT_LE(full_message().encode().size(), 48u);
}

TEST(SonsMessage, MoreThanSevenAssignmentsAreCutToSevenAndStillFit) {
  auto m = full_message();
  for (int i = 0; i < 5; ++i) m.assignments.emplace_back(static_cast<std::int16_t>(200 + i), 3);
  const auto bytes = m.encode();
  EXPECT_LE(bytes.size(), 48u);
  const auto decoded = SonsMessage::decode(bytes);
  ASSERT_TRUE(decoded.has_value());
  ASSERT_EQ(decoded->assignments.size(), SonsMessage::kMaxAssignments);
  const std::vector<std::pair<std::int16_t, std::int8_t>> first_seven(m.assignments.begin(), m.assignments.begin() + 7);
  EXPECT_EQ(decoded->assignments, first_seven);
}

TEST(SonsMessage, DecodeRejectsAForeignPayload) {
  // What an LDR UAV broadcasts: one byte naming its message kind.
  EXPECT_FALSE(SonsMessage::decode({static_cast<std::uint8_t>(controllers::LdrMessage::Beacon)}).has_value());
  EXPECT_FALSE(SonsMessage::decode({static_cast<std::uint8_t>(controllers::LdrMessage::HighDensity)}).has_value());
  // A SoNS-sized payload of another kind.
  auto bytes = full_message().encode();
  bytes[0] = 0x54;
  EXPECT_FALSE(SonsMessage::decode(bytes).has_value());
  EXPECT_FALSE(SonsMessage::decode({}).has_value());
}

TEST(SonsMessage, DecodeRejectsATruncatedPayload) {
  const auto bytes = full_message().encode();
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_FALSE(SonsMessage::decode(hal::Payload(bytes.begin(), bytes.begin() + static_cast<long>(n))).has_value())
        << "first " << n << " of " << bytes.size() << " bytes";
  }
}

// A node reads most messages' header alone. decode() is built on it, so this checks mostly that
// the counts it announces are the lists decode() fills, also for every truncation; the wire format
// itself is checked by hand-laid bytes below.
TEST(SonsMessage, TheHeaderAgreesWithTheWholeDecode) {
  auto with_edges = full_message();
  with_edges.assignments.resize(3);
  with_edges.edges = {{1.25, {0, 1}}, {-0.5, {1, 0}}};
  with_edges.flags |= SonsMessage::Contested;
  for (const auto& m : {full_message(), with_edges, SonsMessage{}}) {
    const auto bytes = m.encode();
    for (std::size_t n = 0; n <= bytes.size(); ++n) {
      const hal::Payload cut(bytes.begin(), bytes.begin() + static_cast<long>(n));
      const auto header = SonsMessage::decode_header(cut);
      const auto whole = SonsMessage::decode(cut);
      ASSERT_EQ(header.has_value(), whole.has_value()) << "first " << n << " of " << bytes.size() << " bytes";
      if (!whole) continue;
      EXPECT_EQ(header->node, whole->node);
      EXPECT_EQ(header->parent, whole->parent);
      EXPECT_EQ(header->sons_rank, whole->sons_rank);
      EXPECT_EQ(header->brain, whole->brain);
      EXPECT_EQ(header->vx, whole->vx);
      EXPECT_EQ(header->vy, whole->vy);
      EXPECT_EQ(header->yaw_rate, whole->yaw_rate);
      EXPECT_EQ(header->flags, whole->flags);
      EXPECT_EQ(header->subtree_count, whole->subtree_count);
      EXPECT_EQ(header->assignments, whole->assignments.size());
      EXPECT_EQ(header->edges, whole->edges.size());
    }
  }
  EXPECT_EQ(SonsMessage::decode_header(with_edges.encode())->edges, 2);
  EXPECT_EQ(SonsMessage::decode_header(with_edges.encode())->assignments, 3);
}

// The header against bytes laid out by hand (the wire format, not the encoder): fields, the edge
// count in the flags' bits 5-6, and what is refused.
TEST(SonsMessage, TheHeaderReadsTheWireFormat) {
  hal::Payload bytes = {0x53,                    // kind
                        0xFB,                    // node -5
                        0x34, 0x12,              // parent 0x1234
                        0x78, 0x56, 0x34, 0x12,  // sons_rank 0x12345678
                        0x02, 0x00,              // brain 2
                        0x00, 0x00, 0x80, 0x3F,  // vx 1.0f
                        0x00, 0x00, 0x00, 0xBF,  // vy -0.5f
                        0x00, 0x00, 0x00, 0x00,  // yaw_rate 0
                        0x31,                    // flags: Go | Contested, one edge (1 << 5)
                        0x07,                    // subtree_count
                        0x01,                    // one assignment
                        0x09, 0x00, 0x02,        // child 9 -> node 2
                        0x64, 0x00, 0x00, 0x40}; // an edge: 1 m, a quarter turn
  const auto h = SonsMessage::decode_header(bytes);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->node, -5);
  EXPECT_EQ(h->parent, 0x1234);
  EXPECT_EQ(h->sons_rank, 0x12345678u);
  EXPECT_EQ(h->brain, 2);
  EXPECT_EQ(h->vx, 1.0f);
  EXPECT_EQ(h->vy, -0.5f);
  EXPECT_EQ(h->flags, SonsMessage::Go | SonsMessage::Contested);
  EXPECT_EQ(h->subtree_count, 7);
  EXPECT_EQ(h->assignments, 1);
  EXPECT_EQ(h->edges, 1);

  auto wrong_kind = bytes;
  wrong_kind[0] = 0x54;
  EXPECT_FALSE(SonsMessage::decode_header(wrong_kind));
  auto three_edges = bytes;  // the two count bits say 3: more than kMaxEdges
  three_edges[22] = 0x60 | 0x01;
  three_edges.resize(48, 0);
  EXPECT_FALSE(SonsMessage::decode_header(three_edges));
  auto too_many_assignments = bytes;  // 9 assignments announced, room for fewer
  too_many_assignments[24] = 9;
  EXPECT_FALSE(SonsMessage::decode_header(too_many_assignments));
  auto edge_cut = bytes;  // the announced edge's last byte missing
  edge_cut.pop_back();
  EXPECT_FALSE(SonsMessage::decode_header(edge_cut));
}

}  // namespace
}  // namespace swarmsweep
