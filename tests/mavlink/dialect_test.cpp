// The messages added for real autopilots (SYS_STATUS, STATUSTEXT, EKF_STATUS_REPORT), the dialect
// CRC_EXTRA table, and the parser's handling of dialect messages it does not decode.
// Golden frames: node-mavlink 2.3.0 / mavlink-mappings 1.0.21-20250824-1 (tests/fake_autopilot's
// pinned packages), MavLinkProtocolV2(sysid 1, compid 1).serialize(message, seq).
#include "swarmsweep/mavlink/frame.hpp"

#include "frame_test_util.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace swarmsweep::mavlink {
namespace {


// An encoder of system 1 component 1 whose next frame has sequence number `seq`.
Encoder encoder_at(std::uint8_t seq) {
  Encoder e(1, 1);
  for (int i = 0; i < seq; ++i) e.encode(Heartbeat{});
  return e;
}

SysStatus golden_sys_status() {
  SysStatus s;
  s.sensors_present = 0x11223344;
  s.sensors_enabled = 0x01020304;
  s.sensors_health = 0x10000001;
  s.load = 500;
  s.voltage_battery = 12600;
  s.current_battery = -150;
  s.drop_rate_comm = 7;
  s.errors_comm = 8;
  s.errors_count1 = 9;
  s.errors_count2 = 10;
  s.errors_count3 = 11;
  s.errors_count4 = 12;
  s.battery_remaining = -1;
  s.sensors_present_extended = 1;
  s.sensors_enabled_extended = 2;
  s.sensors_health_extended = 3;
  return s;
}
const char* const kGoldenSysStatus =
    "fd280000050101010000443322110403020101000010f40138316aff0700080009000a000b000c00ff010000000200000003a9f5";

StatusText golden_status_text() {
  StatusText t;
  t.severity = 4;
  const std::string text = "PreArm: Need Position Estimate";
  std::memcpy(t.text.data(), text.data(), text.size());
  t.id = 0x1234;
  t.chunk_seq = 2;
  return t;
}
const char* const kGoldenStatusText =
    "fd360000060101fd00000450726541726d3a204e65656420506f736974696f6e20457374696d617465000000000000000000000000000000"
    "00000000003412020a64";

EkfStatusReport golden_ekf() {
  EkfStatusReport e;
  e.flags = 0x0217;
  e.velocity_variance = 0.5f;
  e.pos_horiz_variance = 0.25f;
  e.pos_vert_variance = 0.125f;
  e.compass_variance = 1.5f;
  e.terrain_alt_variance = 2.0f;
  e.airspeed_variance = 0.75f;
  return e;
}
const char* const kGoldenEkf = "fd1a0000070101c100000000003f0000803e0000003e0000c03f0000004017020000403f8044";

TEST(Dialect, CrcExtraOfTheNewMessages) {
  EXPECT_EQ(dialect_crc_extra(1), 124);
  EXPECT_EQ(dialect_crc_extra(253), 83);
  EXPECT_EQ(dialect_crc_extra(193), 71);
  EXPECT_EQ(SysStatus::kCrcExtra, 124);
  EXPECT_EQ(StatusText::kCrcExtra, 83);
  EXPECT_EQ(EkfStatusReport::kCrcExtra, 71);
  EXPECT_EQ(crc_extra(SysStatus::kId), 124);
  EXPECT_EQ(crc_extra(StatusText::kId), 83);
  EXPECT_EQ(crc_extra(EkfStatusReport::kId), 71);
}

TEST(Dialect, EveryDecodedMessageAgreesWithTheTable) {
  const std::pair<std::uint32_t, std::uint8_t> decoded[] = {
      {Heartbeat::kId, Heartbeat::kCrcExtra},
      {SysStatus::kId, SysStatus::kCrcExtra},
      {SetMode::kId, SetMode::kCrcExtra},
      {Attitude::kId, Attitude::kCrcExtra},
      {LocalPositionNed::kId, LocalPositionNed::kCrcExtra},
      {CommandLong::kId, CommandLong::kCrcExtra},
      {CommandAck::kId, CommandAck::kCrcExtra},
      {SetPositionTargetLocalNed::kId, SetPositionTargetLocalNed::kCrcExtra},
      {PositionTargetLocalNed::kId, PositionTargetLocalNed::kCrcExtra},
      {DistanceSensor::kId, DistanceSensor::kCrcExtra},
      {Altitude::kId, Altitude::kCrcExtra},
      {EkfStatusReport::kId, EkfStatusReport::kCrcExtra},
      {ExtendedSysState::kId, ExtendedSysState::kCrcExtra},
      {StatusText::kId, StatusText::kCrcExtra},
  };
  for (const auto& [id, extra] : decoded) {
    EXPECT_EQ(crc_extra(id), extra) << "message " << id;
    EXPECT_EQ(dialect_crc_extra(id), extra) << "message " << id;
  }
}

TEST(Dialect, TheTableKnowsOtherMessagesAndNotInventedOnes) {
  EXPECT_EQ(dialect_crc_extra(33), 104);      // GLOBAL_POSITION_INT
  EXPECT_EQ(dialect_crc_extra(24), 24);       // GPS_RAW_INT
  EXPECT_EQ(dialect_crc_extra(147), 154);     // BATTERY_STATUS
  EXPECT_EQ(dialect_crc_extra(150), 134);     // SENSOR_OFFSETS (ardupilotmega)
  EXPECT_EQ(dialect_crc_extra(12920), 20);    // the table's last entry
  EXPECT_FALSE(crc_extra(33)) << "GLOBAL_POSITION_INT is not decoded";
  EXPECT_FALSE(dialect_crc_extra(3));
  EXPECT_FALSE(dialect_crc_extra(9999));
  EXPECT_FALSE(dialect_crc_extra(12921));
  EXPECT_FALSE(dialect_crc_extra(0xFFFFFF));
}

TEST(NewMessages, PackToTheirFullLength) {
  EXPECT_EQ(pack(SysStatus{}).size(), SysStatus::kLength);
  EXPECT_EQ(pack(StatusText{}).size(), StatusText::kLength);
  EXPECT_EQ(pack(EkfStatusReport{}).size(), EkfStatusReport::kLength);
  EXPECT_EQ(SysStatus::kLength, 43u);
  EXPECT_EQ(StatusText::kLength, 54u);
  EXPECT_EQ(EkfStatusReport::kLength, 26u);
}

TEST(NewMessages, EncodeToTheNodeMavlinkBytes) {
  auto sys = encoder_at(5);
  EXPECT_EQ(sys.encode(golden_sys_status()), hex(kGoldenSysStatus));
  auto text = encoder_at(6);
  EXPECT_EQ(text.encode(golden_status_text()), hex(kGoldenStatusText));
  auto ekf = encoder_at(7);
  EXPECT_EQ(ekf.encode(golden_ekf()), hex(kGoldenEkf));
}

TEST(NewMessages, NodeMavlinkFramesParseToTheirFields) {
  Parser parser;
  auto frames = parse(parser, hex(kGoldenSysStatus));
  ASSERT_EQ(frames.size(), 1u);
  const auto s = as<SysStatus>(frames[0]);
  ASSERT_TRUE(s);
  const auto g = golden_sys_status();
  EXPECT_EQ(s->sensors_present, g.sensors_present);
  EXPECT_EQ(s->sensors_enabled, g.sensors_enabled);
  EXPECT_EQ(s->sensors_health, g.sensors_health);
  EXPECT_TRUE(s->sensors_health & kSensorPrearmCheck);
  EXPECT_EQ(s->voltage_battery, 12600);
  EXPECT_EQ(s->current_battery, -150);
  EXPECT_EQ(s->errors_count4, 12);
  EXPECT_EQ(s->battery_remaining, -1);
  EXPECT_EQ(s->sensors_health_extended, 3u);

  frames = parse(parser, hex(kGoldenStatusText));
  ASSERT_EQ(frames.size(), 1u);
  const auto t = as<StatusText>(frames[0]);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->severity, 4);
  EXPECT_EQ(text_of(*t), "PreArm: Need Position Estimate");
  EXPECT_EQ(t->id, 0x1234);
  EXPECT_EQ(t->chunk_seq, 2);

  frames = parse(parser, hex(kGoldenEkf));
  ASSERT_EQ(frames.size(), 1u);
  const auto e = as<EkfStatusReport>(frames[0]);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->flags, 0x0217);
  EXPECT_EQ(e->velocity_variance, 0.5f);
  EXPECT_EQ(e->terrain_alt_variance, 2.0f);
  EXPECT_EQ(e->airspeed_variance, 0.75f);
  EXPECT_EQ(parser.stats().bad_crc, 0u);
}

TEST(NewMessages, RoundTripThroughPackAndUnpack) {
  const auto s = unpack<SysStatus>(pack(golden_sys_status()));
  const auto g = golden_sys_status();
  EXPECT_EQ(std::tie(s.sensors_present, s.sensors_enabled, s.sensors_health, s.load, s.voltage_battery, s.current_battery,
                     s.drop_rate_comm, s.errors_comm, s.errors_count1, s.errors_count2, s.errors_count3, s.errors_count4,
                     s.battery_remaining, s.sensors_present_extended, s.sensors_enabled_extended, s.sensors_health_extended),
            std::tie(g.sensors_present, g.sensors_enabled, g.sensors_health, g.load, g.voltage_battery, g.current_battery,
                     g.drop_rate_comm, g.errors_comm, g.errors_count1, g.errors_count2, g.errors_count3, g.errors_count4,
                     g.battery_remaining, g.sensors_present_extended, g.sensors_enabled_extended, g.sensors_health_extended));
  const auto t = unpack<StatusText>(pack(golden_status_text()));
  const auto gt = golden_status_text();
  EXPECT_EQ(std::tie(t.severity, t.text, t.id, t.chunk_seq), std::tie(gt.severity, gt.text, gt.id, gt.chunk_seq));
  const auto e = unpack<EkfStatusReport>(pack(golden_ekf()));
  const auto ge = golden_ekf();
  EXPECT_EQ(std::tie(e.velocity_variance, e.pos_horiz_variance, e.pos_vert_variance, e.compass_variance,
                     e.terrain_alt_variance, e.flags, e.airspeed_variance),
            std::tie(ge.velocity_variance, ge.pos_horiz_variance, ge.pos_vert_variance, ge.compass_variance,
                     ge.terrain_alt_variance, ge.flags, ge.airspeed_variance));
}

TEST(NewMessages, RoundTripThroughTheEncoderAndParser) {
  Encoder encoder(1, 1);
  std::vector<std::uint8_t> stream;
  for (const auto& bytes : {encoder.encode(golden_sys_status()), encoder.encode(golden_status_text()), encoder.encode(golden_ekf())}) {
    stream.insert(stream.end(), bytes.begin(), bytes.end());
  }
  Parser parser;
  const auto frames = parse(parser, stream);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(as<SysStatus>(frames[0])->sensors_health, golden_sys_status().sensors_health);
  EXPECT_EQ(as<SysStatus>(frames[0])->sensors_health_extended, 3u);
  EXPECT_EQ(text_of(*as<StatusText>(frames[1])), "PreArm: Need Position Estimate");
  EXPECT_EQ(as<StatusText>(frames[1])->chunk_seq, 2);
  EXPECT_EQ(as<EkfStatusReport>(frames[2])->flags, 0x0217);
  EXPECT_EQ(as<EkfStatusReport>(frames[2])->airspeed_variance, 0.75f);
  EXPECT_FALSE(as<StatusText>(frames[0]));
}

TEST(NewMessages, AnOlderSenderWithoutTheExtensionsIsUnderstood) {
  // SYS_STATUS of 31 bytes and EKF_STATUS_REPORT of 22 (no extension fields).
  Frame sys;
  sys.msgid = SysStatus::kId;
  sys.payload = pack(golden_sys_status());
  sys.payload.resize(31);
  Frame ekf;
  ekf.msgid = EkfStatusReport::kId;
  ekf.payload = pack(golden_ekf());
  ekf.payload.resize(22);
  Parser parser;
  const auto a = parse(parser, serialize(sys, SysStatus::kCrcExtra));
  const auto b = parse(parser, serialize(ekf, EkfStatusReport::kCrcExtra));
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(as<SysStatus>(a[0])->battery_remaining, -1);
  EXPECT_EQ(as<SysStatus>(a[0])->sensors_health_extended, 0u);
  EXPECT_EQ(as<EkfStatusReport>(b[0])->flags, 0x0217);
  EXPECT_EQ(as<EkfStatusReport>(b[0])->airspeed_variance, 0.0f);
}

TEST(StatusTextOf, StopsAtTheTerminatingZero) {
  StatusText m;
  std::memcpy(m.text.data(), "hello\0world", 11);
  EXPECT_EQ(text_of(m), "hello");
  EXPECT_EQ(text_of(StatusText{}), "");
}

TEST(StatusTextOf, FiftyCharactersHaveNoTerminatingZero) {
  StatusText m;
  const std::string fifty = "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMN";
  ASSERT_EQ(fifty.size(), 50u);
  std::memcpy(m.text.data(), fifty.data(), 50);
  m.id = 7;  // the extension right after the text is not part of it
  EXPECT_EQ(text_of(m), fifty);
  Encoder encoder(1, 1);
  Parser parser;
  const auto frames = parse(parser, encoder.encode(m));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(text_of(*as<StatusText>(frames[0])), fifty);
}

// GLOBAL_POSITION_INT (id 33, CRC_EXTRA 104) is in the dialect but not decoded. Its payload
// holds what looks like the start of a HEARTBEAT frame (0xFD, length 1, ... id 0): skipping the
// frame byte by byte would try that false start and count a bad CRC.
Frame global_position_with_a_false_start() {
  Frame f;
  f.sysid = 1;
  f.compid = 1;
  f.msgid = 33;
  f.payload.assign(28, 0x11);
  const std::uint8_t false_start[] = {kMagicV2, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0x42, 0x99, 0x98};
  std::copy(std::begin(false_start), std::end(false_start), f.payload.begin() + 4);
  return f;
}

TEST(Parser, AnUndecodedDialectMessageIsHandedOnWhole) {
  const Frame gpi = global_position_with_a_false_start();
  auto stream = serialize(gpi, 104);
  Encoder encoder(1, 1);
  const auto hb = encoder.encode(Heartbeat{});
  stream.insert(stream.end(), hb.begin(), hb.end());
  Parser parser;
  const auto frames = parse(parser, stream);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].msgid, 33u);
  EXPECT_EQ(frames[0].payload, gpi.payload);
  EXPECT_FALSE(as<Heartbeat>(frames[0]));
  EXPECT_FALSE(as<Attitude>(frames[0]));
  EXPECT_TRUE(as<Heartbeat>(frames[1]));
  EXPECT_EQ(parser.stats().frames, 2u);
  EXPECT_EQ(parser.stats().bad_crc, 0u) << "the 0xFD inside the payload was tried as a frame";
  EXPECT_EQ(parser.stats().unknown_message, 0u);
  EXPECT_EQ(parser.stats().skipped_bytes, 0u);
}

TEST(Parser, AnUndecodedDialectMessageWithABadCrcIsStillRejected) {
  auto bytes = serialize(global_position_with_a_false_start(), 104);
  bytes[12] ^= 0x01;  // a payload byte
  Parser parser;
  parse(parser, bytes);
  EXPECT_EQ(parser.stats().frames, 0u);
  EXPECT_GE(parser.stats().bad_crc, 1u);
  // The wrong CRC_EXTRA (that of another message) is refused too.
  Parser other;
  EXPECT_TRUE(parse(other, serialize(global_position_with_a_false_start(), 105)).empty());
  EXPECT_GE(other.stats().bad_crc, 1u);
}

TEST(Parser, AnIdInNoDialectStillCountsAsUnknown) {
  Frame f;
  f.sysid = 1;
  f.compid = 1;
  f.msgid = 9999;
  f.payload = {1, 2, 3};
  Encoder encoder(1, 1);
  auto stream = serialize(f, 0);
  const auto hb = encoder.encode(Heartbeat{});
  stream.insert(stream.end(), hb.begin(), hb.end());
  Parser parser;
  const auto frames = parse(parser, stream);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(as<Heartbeat>(frames[0]));
  EXPECT_EQ(parser.stats().unknown_message, 1u);
}

TEST(Parser, DiscardPartialDropsAnIncompleteTail) {
  Encoder encoder(1, 1);
  StatusText long_text;
  long_text.text.fill('x');
  const auto first = encoder.encode(long_text);
  const auto second = encoder.encode(Heartbeat{});
  Parser parser;
  // A datagram that ends with the first 12 bytes of a frame (its header claims 51 bytes of payload).
  const std::vector<std::uint8_t> tail(first.begin(), first.begin() + 12);
  EXPECT_TRUE(parse(parser, tail).empty());
  parser.discard_partial();
  EXPECT_EQ(parser.stats().skipped_bytes, 12u);
  // The next datagram's frame is taken alone, not as the rest of the false start.
  const auto frames = parse(parser, second);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(as<Heartbeat>(frames[0]));
  EXPECT_EQ(parser.stats().bad_crc, 0u);
  EXPECT_EQ(parser.stats().frames, 1u);
  // Without the discard, the false start holds the next datagram's frame back as its payload.
  Parser kept;
  parse(kept, tail);
  EXPECT_TRUE(parse(kept, second).empty());
  EXPECT_EQ(kept.stats().frames, 0u);
}

TEST(Parser, DiscardPartialKeepsNothingButIsHarmlessWhenEmpty) {
  Parser parser;
  parser.discard_partial();
  EXPECT_EQ(parser.stats().skipped_bytes, 0u);
  Encoder encoder(1, 1);
  EXPECT_EQ(parse(parser, encoder.encode(Heartbeat{})).size(), 1u);
  parser.discard_partial();
  EXPECT_EQ(parser.stats().skipped_bytes, 0u) << "a complete frame left bytes behind";
}

}  // namespace
}  // namespace swarmsweep::mavlink
