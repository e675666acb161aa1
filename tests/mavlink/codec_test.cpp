// MAVLink v2 codec (issue 6): REFERENCE.md's golden vectors, round trips of every message,
// truncation, rejection of bad frames, resynchronisation after garbage, and signing.
#include "swarmsweep/mavlink/crc.hpp"
#include "swarmsweep/mavlink/frame.hpp"

#include "frame_test_util.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace swarmsweep::mavlink {
namespace {


std::vector<Frame> parse(const std::vector<std::uint8_t>& bytes) {
  Parser parser;
  return parse(parser, bytes);
}

TEST(Crc, CheckValueOfMcrf4xx) {
  const std::string text = "123456789";
  EXPECT_EQ(crc_calculate(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), 0x6F91);
}

TEST(Golden, HeartbeatEncodesToTheReferenceBytes) {
  Heartbeat hb;
  hb.type = 2;
  hb.autopilot = 12;
  hb.base_mode = 0x81;
  hb.custom_mode = 393216;
  hb.system_status = 4;
  hb.mavlink_version = 3;
  Encoder encoder(1, 1);
  EXPECT_EQ(encoder.encode(hb), hex("fd09000000010100000000000600020c810403d291"));
}

TEST(Golden, SetPositionTargetEncodesToTheReferenceBytes) {
  SetPositionTargetLocalNed sp;
  sp.time_boot_ms = 123456;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.coordinate_frame = frame::kBodyNed;
  sp.type_mask = kMaskVelocityAndYawRate;
  sp.vx = 1.5f;
  sp.vy = -0.5f;
  sp.vz = -0.25f;
  sp.yaw_rate = 0.125f;
  Encoder encoder(1, 191);
  encoder.encode(Heartbeat{});  // sequence 0
  EXPECT_EQ(encoder.encode(sp), hex("fd3500000101bf54000040e201000000000000000000000000000000c03f000000bf000080be00000000000000"
                                    "0000000000000000000000003ec7050101086056"));
}

TEST(Golden, AllZeroPayloadKeepsItsFirstByteAndTheShortFormIsAccepted) {
  Encoder encoder(1, 1);
  for (int i = 0; i < 7; ++i) encoder.encode(Heartbeat{});
  const auto spec_form = hex("fd0100000701014d000000e363");
  EXPECT_EQ(encoder.encode(CommandAck{}), spec_form);
  // node-mavlink's zero-length form of the same message (its CRC recomputed over no payload).
  Frame empty;
  empty.seq = 7;
  empty.sysid = 1;
  empty.compid = 1;
  empty.msgid = CommandAck::kId;
  const auto zero_length = serialize(empty, CommandAck::kCrcExtra);
  for (const auto& bytes : {spec_form, zero_length}) {
    const auto frames = parse(bytes);
    ASSERT_EQ(frames.size(), 1u);
    const auto ack = as<CommandAck>(frames[0]);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->command, 0);
    EXPECT_EQ(ack->result, 0);
  }
}

TEST(Golden, ReferenceFramesParseToTheirFields) {
  const auto frames = parse(hex("fd09000000010100000000000600020c810403d291"));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].sysid, 1);
  const auto hb = as<Heartbeat>(frames[0]);
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->custom_mode, 393216u);
  EXPECT_EQ(hb->base_mode, 0x81);
  EXPECT_FALSE(as<Attitude>(frames[0]));
}

// Every supported message, with every field set to a distinct value, survives encode + parse.
template <typename M>
M round_trip(const M& m) {
  Encoder encoder(42, 7);
  const auto frames = parse(encoder.encode(m));
  EXPECT_EQ(frames.size(), 1u);
  if (frames.empty()) return M{};
  EXPECT_EQ(frames[0].sysid, 42);
  EXPECT_EQ(frames[0].compid, 7);
  EXPECT_LE(frames[0].payload.size(), M::kLength);
  const auto out = as<M>(frames[0]);
  EXPECT_TRUE(out);
  return out.value_or(M{});
}

TEST(RoundTrip, EveryMessage) {
  Heartbeat hb{0x00060000, 2, 12, 0x81, 4, 3};
  const auto hb2 = round_trip(hb);
  EXPECT_EQ(std::tie(hb2.custom_mode, hb2.type, hb2.autopilot, hb2.base_mode, hb2.system_status, hb2.mavlink_version),
            std::tie(hb.custom_mode, hb.type, hb.autopilot, hb.base_mode, hb.system_status, hb.mavlink_version));

  SetMode sm{4, 1, 1};
  const auto sm2 = round_trip(sm);
  EXPECT_EQ(std::tie(sm2.custom_mode, sm2.target_system, sm2.base_mode), std::tie(sm.custom_mode, sm.target_system, sm.base_mode));

  Attitude at{1000, 0.1f, -0.2f, 3.0f, 0.01f, -0.02f, 0.5f};
  const auto at2 = round_trip(at);
  EXPECT_EQ(std::tie(at2.time_boot_ms, at2.roll, at2.pitch, at2.yaw, at2.rollspeed, at2.pitchspeed, at2.yawspeed),
            std::tie(at.time_boot_ms, at.roll, at.pitch, at.yaw, at.rollspeed, at.pitchspeed, at.yawspeed));

  LocalPositionNed lp{5, 1, 2, -1.5f, 0.5f, -0.5f, 0.1f};
  const auto lp2 = round_trip(lp);
  EXPECT_EQ(std::tie(lp2.time_boot_ms, lp2.x, lp2.y, lp2.z, lp2.vx, lp2.vy, lp2.vz), std::tie(lp.time_boot_ms, lp.x, lp.y, lp.z, lp.vx, lp.vy, lp.vz));

  CommandLong cl{{1, 2, 3, 4, 5, 6, 1.5f}, command::kNavTakeoff, 1, 1, 0};
  const auto cl2 = round_trip(cl);
  EXPECT_EQ(cl2.param, cl.param);
  EXPECT_EQ(std::tie(cl2.command, cl2.target_system, cl2.target_component), std::tie(cl.command, cl.target_system, cl.target_component));

  CommandAck ca{command::kComponentArmDisarm, kResultDenied, 50, -7, 3, 4};
  const auto ca2 = round_trip(ca);
  EXPECT_EQ(std::tie(ca2.command, ca2.result, ca2.progress, ca2.result_param2, ca2.target_system, ca2.target_component),
            std::tie(ca.command, ca.result, ca.progress, ca.result_param2, ca.target_system, ca.target_component));

  SetPositionTargetLocalNed sp{9, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, kMaskVelocityAndYawRate, 1, 1, frame::kBodyOffsetNed};
  const auto sp2 = round_trip(sp);
  EXPECT_EQ(std::tie(sp2.time_boot_ms, sp2.x, sp2.vx, sp2.vz, sp2.afz, sp2.yaw, sp2.yaw_rate, sp2.type_mask, sp2.coordinate_frame),
            std::tie(sp.time_boot_ms, sp.x, sp.vx, sp.vz, sp.afz, sp.yaw, sp.yaw_rate, sp.type_mask, sp.coordinate_frame));

  PositionTargetLocalNed pt{9, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 0x0DFF, frame::kLocalNed};
  const auto pt2 = round_trip(pt);
  EXPECT_EQ(std::tie(pt2.y, pt2.vy, pt2.afx, pt2.type_mask, pt2.coordinate_frame), std::tie(pt.y, pt.vy, pt.afx, pt.type_mask, pt.coordinate_frame));

  DistanceSensor ds{77, 10, 800, 150, 1, 2, 25, 3, 0.5f, 0.25f, {1, 0, 0, 0}, 90};
  const auto ds2 = round_trip(ds);
  EXPECT_EQ(std::tie(ds2.current_distance, ds2.orientation, ds2.horizontal_fov, ds2.signal_quality),
            std::tie(ds.current_distance, ds.orientation, ds.horizontal_fov, ds.signal_quality));
  EXPECT_EQ(ds2.quaternion, ds.quaternion);

  Altitude al{123456789012ULL, 1, 2, 3, 1.5f, 5, 1.45f};
  const auto al2 = round_trip(al);
  EXPECT_EQ(std::tie(al2.time_usec, al2.altitude_relative, al2.bottom_clearance), std::tie(al.time_usec, al.altitude_relative, al.bottom_clearance));

  ExtendedSysState es{0, 2};
  EXPECT_EQ(round_trip(es).landed_state, 2);
}

TEST(Truncation, TrailingZerosAreStrippedAndRestored) {
  CommandAck ack{command::kComponentArmDisarm, kResultAccepted};  // extensions all zero
  Encoder encoder(1, 1);
  const auto bytes = encoder.encode(ack);
  EXPECT_EQ(bytes[1], 2);  // command only; result 0 and the extensions stripped
  const auto frames = parse(bytes);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].payload.size(), 2u);
  EXPECT_EQ(as<CommandAck>(frames[0])->command, command::kComponentArmDisarm);
  EXPECT_EQ(as<CommandAck>(frames[0])->result_param2, 0);
  // A sender without the extensions (3-byte payload) is understood the same way.
  Frame old_sender;
  old_sender.msgid = CommandAck::kId;
  old_sender.payload = {0x90, 0x01, kResultDenied};
  const auto old = parse(serialize(old_sender, CommandAck::kCrcExtra));
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(as<CommandAck>(old[0])->result, kResultDenied);
}

TEST(Rejection, BadCrcUnknownIncompatFlagsAndUnknownMessages) {
  Encoder encoder(1, 1);
  auto bad_crc = encoder.encode(Heartbeat{});
  bad_crc.back() ^= 0x01;
  auto bad_flags = encoder.encode(Heartbeat{});
  bad_flags[2] = 0x02;  // an incompatibility flag we do not know (the CRC is still right for it)
  Frame unknown;
  unknown.msgid = 9999;
  unknown.payload = {1, 2, 3};
  auto unknown_bytes = serialize(unknown, 0);
  // Recompute the CRC of the bad-flag frame, so that only the flag is wrong.
  std::uint16_t crc = crc_accumulate(Heartbeat::kCrcExtra, crc_calculate(bad_flags.data() + 1, bad_flags.size() - 3));
  bad_flags[bad_flags.size() - 2] = static_cast<std::uint8_t>(crc);
  bad_flags[bad_flags.size() - 1] = static_cast<std::uint8_t>(crc >> 8);

  // Each where a frame is due (as datagrams: the parser is in step again after each).
  Parser parser;
  EXPECT_TRUE(parse(parser, bad_crc).empty());
  parser.discard_partial();
  EXPECT_TRUE(parse(parser, bad_flags).empty());
  parser.discard_partial();
  EXPECT_TRUE(parse(parser, unknown_bytes).empty());
  EXPECT_EQ(parser.stats().bad_crc, 1u);
  EXPECT_EQ(parser.stats().unknown_incompat_flags, 1u);
  EXPECT_EQ(parser.stats().unknown_message, 1u);
  EXPECT_EQ(parser.stats().frames, 0u);
  // The parser is not stuck: a good frame after them is taken.
  EXPECT_EQ(parse(parser, encoder.encode(Heartbeat{})).size(), 1u);
}

// While resynchronising after garbage, start bytes that begin no frame are expected, not faults
// of the link: they are not counted as bad CRCs. A frame of an unknown id met in step is skipped
// whole, so a start byte inside its payload is never taken for a frame.
TEST(Rejection, FalseStartsWhileResynchronisingAreNotBadCrcs) {
  Encoder encoder(1, 1);
  const auto good = encoder.encode(Heartbeat{});
  auto bad = encoder.encode(Heartbeat{});
  bad.back() ^= 0x01;
  std::vector<std::uint8_t> stream = {0x11, 0x22};  // garbage: out of step
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), good.begin(), good.end());
  Frame unknown;  // an unknown id whose payload holds what looks like the start of a HEARTBEAT
  unknown.msgid = 9999;
  unknown.payload = {0xFD, 0x09, 0x00, 0x00, 0x00, 0x01, 0x01, 0x00, 0x00, 0x00, 1, 2, 3, 4, 5, 6, 7, 8, 9, 0xAA, 0xBB};
  const auto unknown_bytes = serialize(unknown, 0);
  stream.insert(stream.end(), unknown_bytes.begin(), unknown_bytes.end());
  stream.insert(stream.end(), good.begin(), good.end());
  Parser parser;
  EXPECT_EQ(parse(parser, stream).size(), 2u);
  EXPECT_EQ(parser.stats().bad_crc, 0u);
  EXPECT_EQ(parser.stats().resync_rejects, 1u);
  EXPECT_EQ(parser.stats().unknown_message, 1u);
}

TEST(Resync, GarbageBetweenAndInsidePacketsIsSkipped) {
  Encoder encoder(3, 1);
  std::vector<std::uint8_t> stream = {0x00, 0xFD, 0xFD, 0x05, 0x42, 0xFE, 0x09};  // noise, two false starts
  std::vector<std::uint32_t> sent;
  std::mt19937 rng(5);
  for (int i = 0; i < 50; ++i) {
    Attitude a;
    a.time_boot_ms = static_cast<std::uint32_t>(i);
    const auto bytes = encoder.encode(a);
    stream.insert(stream.end(), bytes.begin(), bytes.end());
    sent.push_back(a.time_boot_ms);
    for (int g = 0; g < i % 5; ++g) stream.push_back(static_cast<std::uint8_t>(rng()));  // garbage
  }
  // Fed in awkward pieces: a frame arrives split across reads.
  Parser parser;
  std::vector<std::uint32_t> got;
  for (std::size_t at = 0; at < stream.size(); at += 7) {
    const std::size_t n = std::min<std::size_t>(7, stream.size() - at);
    parser.feed({stream.data() + at, n}, [&](const Frame& f) {
      if (auto a = as<Attitude>(f)) got.push_back(a->time_boot_ms);
    });
  }
  EXPECT_EQ(got, sent);
  EXPECT_GT(parser.stats().skipped_bytes, 0u);
}

TEST(Signing, RoundTripAndWrongKeyAndReplay) {
  const SecretKey key = key_from_text("swarmsweep test key");
  std::uint64_t now = 1000;
  Encoder signer(1, 1, Signer(key, 2, [&] { return now; }));
  const auto signed_frame = signer.encode(Heartbeat{});
  EXPECT_EQ(signed_frame[2] & kIncompatSigned, kIncompatSigned);
  EXPECT_EQ(signed_frame.size(), kHeaderBytes + signed_frame[1] + 2 + kSignatureBytes);

  Parser good(Verifier(key, false));
  const auto frames = parse(good, signed_frame);
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_TRUE(frames[0].signature);
  EXPECT_EQ((*frames[0].signature)[0], 2);  // link id
  EXPECT_EQ(parse(good, signed_frame).size(), 0u) << "a replayed frame must be refused";
  EXPECT_EQ(good.stats().bad_signature, 1u);
  ++now;
  EXPECT_EQ(parse(good, signer.encode(Heartbeat{})).size(), 1u);

  Parser wrong(Verifier(key_from_text("another key"), false));
  EXPECT_TRUE(parse(wrong, signed_frame).empty());
  EXPECT_EQ(wrong.stats().bad_signature, 1u);

  Encoder plain(1, 1);
  EXPECT_TRUE(parse(good, plain.encode(Heartbeat{})).empty());
  EXPECT_EQ(good.stats().unsigned_rejected, 1u);
  Parser lenient(Verifier(key, true));
  EXPECT_EQ(parse(lenient, plain.encode(Heartbeat{})).size(), 1u);

  auto tampered = signer.encode(Heartbeat{});
  tampered[kHeaderBytes + 1] ^= 0x10;  // a payload byte; fix the CRC so that only the signature catches it
  const std::uint8_t len = tampered[1];
  std::uint16_t crc = crc_accumulate(Heartbeat::kCrcExtra, crc_calculate(tampered.data() + 1, kHeaderBytes - 1 + len));
  tampered[kHeaderBytes + len] = static_cast<std::uint8_t>(crc);
  tampered[kHeaderBytes + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  Parser fresh(Verifier(key, false));
  EXPECT_TRUE(parse(fresh, tampered).empty());
  EXPECT_EQ(fresh.stats().bad_signature, 1u);
}

// A replay dressed as a new stream (another link id) is refused when it is more than a minute
// older than the newest accepted timestamp.
TEST(Signing, ANewStreamMoreThanAMinuteOldIsRefused) {
  const SecretKey key = key_from_text("swarmsweep test key");
  const std::uint64_t minute = 60 * 100'000;
  std::uint64_t now = 10 * minute;
  Encoder current(1, 1, Signer(key, 1, [&] { return now; }));
  Parser parser(Verifier(key, false));
  ASSERT_EQ(parse(parser, current.encode(Heartbeat{})).size(), 1u);
  std::uint64_t old = now - minute - 1;
  Encoder stale(1, 1, Signer(key, 7, [&] { return old; }));
  EXPECT_TRUE(parse(parser, stale.encode(Heartbeat{})).empty());
  old = now - minute + 100;
  Encoder recent(1, 1, Signer(key, 8, [&] { return old; }));
  EXPECT_EQ(parse(parser, recent.encode(Heartbeat{})).size(), 1u);
}

TEST(Signing, KeysFromHexOrPassphrase) {
  const auto k = key_from_text(std::string(62, '0') + "ff");
  EXPECT_EQ(k[31], 0xFF);
  EXPECT_EQ(k[0], 0x00);
  EXPECT_NE(key_from_text("a"), key_from_text("b"));
  EXPECT_EQ(key_from_text("a"), key_from_text("a"));
}

}  // namespace
}  // namespace swarmsweep::mavlink
