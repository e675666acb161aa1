// MAVLink 2 message signing: a 13-byte trailer (link id, 48-bit timestamp in 10 us since
// 2015-01-01, the first 6 bytes of SHA-256(key + header + payload + CRC + link id + timestamp)).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <tuple>

namespace swarmsweep::mavlink {

using SecretKey = std::array<std::uint8_t, 32>;
using SignatureBytes = std::array<std::uint8_t, 13>;

// A key from 64 hex digits, or else the SHA-256 of a passphrase (as MAVProxy's "signing setup" does).
SecretKey key_from_text(const std::string& text);

// Timestamp source: 10 us units since 2015-01-01 (the default reads the system clock).
using SigningClock = std::function<std::uint64_t()>;
std::uint64_t signing_time_now();

// The 6 signature bytes over `signed_part` (header, payload, CRC, link id and timestamp).
std::array<std::uint8_t, 6> signature_of(const SecretKey& key, std::span<const std::uint8_t> signed_part);

class Signer {
 public:
  Signer(const SecretKey& key, std::uint8_t link_id, SigningClock clock = signing_time_now);
  // Appends the trailer for a frame whose bytes (header..CRC, the signed flag already set) are given.
  SignatureBytes sign(std::span<const std::uint8_t> frame_without_signature);

 private:
  SecretKey key_;
  std::uint8_t link_id_;
  SigningClock clock_;
  std::uint64_t last_ = 0;  // timestamps increase by at least one per message
};

class Verifier {
 public:
  Verifier(const SecretKey& key, bool accept_unsigned);
  bool accept_unsigned() const { return accept_unsigned_; }
  // True if the signature matches and its timestamp is newer than the last accepted one of the
  // same (sysid, compid, link id) stream; a stream not seen before must be at most a minute older
  // than the newest timestamp accepted (the signing spec). The frame is header..CRC, the trailer
  // its 13 bytes.
  bool verify(std::span<const std::uint8_t> frame_without_signature, const SignatureBytes& trailer, std::uint8_t sysid,
              std::uint8_t compid);

 private:
  SecretKey key_;
  bool accept_unsigned_;
  std::map<std::tuple<std::uint8_t, std::uint8_t, std::uint8_t>, std::uint64_t> last_;
  std::uint64_t newest_ = 0;
};

}  // namespace swarmsweep::mavlink
