// MAVLink v2 framing: building frames (sequence numbers, payload truncation, CRC with CRC_EXTRA,
// optional signing) and a streaming parser that resynchronises after garbage and drops frames with
// a bad CRC, unknown incompatibility flags, an unknown message id or a bad signature (counted as a
// fault only where a frame was due, not while resynchronising). Frames of
// dialect messages the codec does not decode are checked and handed on too (as<M>() gives nothing).
#pragma once

#include "swarmsweep/mavlink/messages.hpp"
#include "swarmsweep/mavlink/signing.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace swarmsweep::mavlink {

constexpr std::uint8_t kMagicV2 = 0xFD;
constexpr std::uint8_t kIncompatSigned = 0x01;
constexpr std::size_t kHeaderBytes = 10;  // magic .. msgid
constexpr std::size_t kSignatureBytes = 13;

struct Frame {
  std::uint8_t incompat_flags = 0, compat_flags = 0, seq = 0, sysid = 0, compid = 0;
  std::uint32_t msgid = 0;
  Payload payload;  // as carried on the wire (possibly truncated); unpack() zero-fills
  std::optional<SignatureBytes> signature;
};

// Senders strip trailing zero bytes, but never the first byte.
Payload truncated(Payload payload);

// The frame's bytes: header, payload (as given), CRC, and the signature if `signer` is given.
std::vector<std::uint8_t> serialize(Frame frame, std::uint8_t crc_extra, Signer* signer = nullptr);

// Builds frames of one system/component with consecutive sequence numbers.
class Encoder {
 public:
  Encoder(std::uint8_t sysid, std::uint8_t compid, std::optional<Signer> signer = std::nullopt)
      : sysid_(sysid), compid_(compid), signer_(std::move(signer)) {}
  template <typename M>
  std::vector<std::uint8_t> encode(const M& message) {
    Frame f;
    f.seq = seq_++;
    f.sysid = sysid_;
    f.compid = compid_;
    f.msgid = M::kId;
    f.payload = truncated(pack(message));
    return serialize(std::move(f), M::kCrcExtra, signer_ ? &*signer_ : nullptr);
  }

 private:
  std::uint8_t sysid_, compid_;
  std::uint8_t seq_ = 0;
  std::optional<Signer> signer_;
};

struct ParserStats {
  std::uint64_t frames = 0;
  std::uint64_t bad_crc = 0;
  std::uint64_t unknown_incompat_flags = 0;
  std::uint64_t unknown_message = 0;
  std::uint64_t bad_signature = 0;
  std::uint64_t unsigned_rejected = 0;
  std::uint64_t skipped_bytes = 0;  // bytes that started no valid frame
  std::uint64_t resync_rejects = 0;  // start bytes that began no frame while resynchronising
};

class Parser {
 public:
  using Handler = std::function<void(const Frame&)>;
  // With a verifier, signed frames must verify and unsigned ones are dropped unless it accepts them.
  explicit Parser(std::optional<Verifier> verifier = std::nullopt) : verifier_(std::move(verifier)) {}
  void feed(std::span<const std::uint8_t> bytes, const Handler& on_frame);
  // Drops an incomplete frame at the end of what was fed: a datagram holds whole frames, so what
  // is left of one after it is a false start, not the beginning of the next datagram's frame.
  void discard_partial();
  const ParserStats& stats() const { return stats_; }

 private:
  // Tries to take one frame at the start of the buffer: consumed bytes, or 0 to wait for more.
  std::size_t take_one(const Handler& on_frame);

  std::vector<std::uint8_t> buffer_;
  bool aligned_ = true;  // the buffer starts where a frame is due (after a valid one)
  std::optional<Verifier> verifier_;
  ParserStats stats_;
};

// A frame's message, if it is that message.
template <typename M>
std::optional<M> as(const Frame& f) {
  if (f.msgid != M::kId) return std::nullopt;
  return unpack<M>(f.payload);
}

}  // namespace swarmsweep::mavlink
