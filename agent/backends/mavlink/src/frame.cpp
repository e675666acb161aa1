#include "swarmsweep/mavlink/frame.hpp"

#include "swarmsweep/mavlink/crc.hpp"

#include <algorithm>

namespace swarmsweep::mavlink {

Payload truncated(Payload payload) {
  while (payload.size() > 1 && payload.back() == 0) payload.pop_back();
  return payload;
}

std::vector<std::uint8_t> serialize(Frame f, std::uint8_t crc_extra, Signer* signer) {
  if (signer) f.incompat_flags |= kIncompatSigned;
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderBytes + f.payload.size() + 2 + kSignatureBytes);
  out.insert(out.end(), {kMagicV2, static_cast<std::uint8_t>(f.payload.size()), f.incompat_flags, f.compat_flags, f.seq,
                         f.sysid, f.compid, static_cast<std::uint8_t>(f.msgid), static_cast<std::uint8_t>(f.msgid >> 8),
                         static_cast<std::uint8_t>(f.msgid >> 16)});
  out.insert(out.end(), f.payload.begin(), f.payload.end());
  std::uint16_t crc = crc_calculate(out.data() + 1, out.size() - 1);
  crc = crc_accumulate(crc_extra, crc);
  out.push_back(static_cast<std::uint8_t>(crc));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
  if (signer) {
    const auto trailer = signer->sign(out);
    out.insert(out.end(), trailer.begin(), trailer.end());
  }
  return out;
}

void Parser::discard_partial() {
  stats_.skipped_bytes += buffer_.size();
  buffer_.clear();
  aligned_ = true;  // the next datagram starts with a frame
}

void Parser::feed(std::span<const std::uint8_t> bytes, const Handler& on_frame) {
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  std::size_t at = 0;
  for (;;) {
    // Skip to the next start byte.
    const auto start = std::find(buffer_.begin() + static_cast<std::ptrdiff_t>(at), buffer_.end(), kMagicV2);
    const auto skipped = static_cast<std::size_t>(start - buffer_.begin()) - at;
    stats_.skipped_bytes += skipped;
    if (skipped > 0) aligned_ = false;
    at += skipped;
    if (start == buffer_.end()) break;
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(at));
    at = 0;
    const std::size_t used = take_one(on_frame);
    if (used == 0) break;  // incomplete: wait for more bytes
    at = used;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(std::min(at, buffer_.size())));
}

std::size_t Parser::take_one(const Handler& on_frame) {
  if (buffer_.size() < kHeaderBytes) return 0;
  const std::uint8_t len = buffer_[1], incompat = buffer_[2];
  // A start byte that begins no valid frame is skipped alone, so that a frame inside it is found.
  // Only where a frame was due (right after a valid one) is that a fault of the link; while
  // resynchronising, start bytes inside other frames' payloads fail as a matter of course.
  const auto reject = [&](std::uint64_t& counter) {
    if (aligned_) ++counter;
    else ++stats_.resync_rejects;
    aligned_ = false;
    ++stats_.skipped_bytes;
    return std::size_t{1};
  };
  if (incompat & ~kIncompatSigned) return reject(stats_.unknown_incompat_flags);
  const bool is_signed = incompat & kIncompatSigned;
  const std::size_t unsigned_size = kHeaderBytes + len + 2;
  const std::size_t total = unsigned_size + (is_signed ? kSignatureBytes : 0);
  if (buffer_.size() < total) return 0;
  Frame f;
  f.incompat_flags = incompat;
  f.compat_flags = buffer_[3];
  f.seq = buffer_[4];
  f.sysid = buffer_[5];
  f.compid = buffer_[6];
  f.msgid = buffer_[7] | (buffer_[8] << 8) | (static_cast<std::uint32_t>(buffer_[9]) << 16);
  // Frames of messages we do not decode are still checked against their dialect's CRC_EXTRA and
  // passed on whole: skipping them byte by byte would find false start bytes in their payloads.
  const auto extra = frame_crc_extra(f.msgid);
  if (!extra && aligned_) {
    // In step with the stream, a message of another dialect is skipped whole (it cannot be
    // checked), as the reference parser does, rather than searched for start bytes.
    ++stats_.unknown_message;
    stats_.skipped_bytes += total;
    return total;
  }
  if (!extra) return reject(stats_.unknown_message);
  std::uint16_t crc = crc_calculate(buffer_.data() + 1, kHeaderBytes - 1 + len);
  crc = crc_accumulate(*extra, crc);
  const std::uint16_t sent = buffer_[kHeaderBytes + len] | (buffer_[kHeaderBytes + len + 1] << 8);
  if (crc != sent) return reject(stats_.bad_crc);
  if (is_signed) {
    SignatureBytes t{};
    std::copy_n(buffer_.begin() + static_cast<std::ptrdiff_t>(unsigned_size), kSignatureBytes, t.begin());
    if (verifier_ && !verifier_->verify({buffer_.data(), unsigned_size}, t, f.sysid, f.compid)) {
      return reject(stats_.bad_signature);
    }
    f.signature = t;
  } else if (verifier_ && !verifier_->accept_unsigned()) {
    ++stats_.unsigned_rejected;
    return total;  // a valid frame, refused as a whole
  }
  f.payload.assign(buffer_.begin() + kHeaderBytes, buffer_.begin() + static_cast<std::ptrdiff_t>(kHeaderBytes + len));
  ++stats_.frames;
  aligned_ = true;
  on_frame(f);
  return total;
}

}  // namespace swarmsweep::mavlink
