#include "swarmsweep/mavlink/signing.hpp"

#include <openssl/evp.h>

#include <chrono>
#include <stdexcept>
#include <vector>

namespace swarmsweep::mavlink {

namespace {
std::array<std::uint8_t, 32> sha256(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b = {}) {
  std::array<std::uint8_t, 32> digest{};
  unsigned int n = 0;
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  const bool ok = ctx && EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) == 1 && EVP_DigestUpdate(ctx, a.data(), a.size()) == 1 &&
                  EVP_DigestUpdate(ctx, b.data(), b.size()) == 1 && EVP_DigestFinal_ex(ctx, digest.data(), &n) == 1;
  EVP_MD_CTX_free(ctx);
  if (!ok) throw std::runtime_error("SHA-256 failed (OpenSSL)");
  return digest;
}

std::uint64_t timestamp_of(const SignatureBytes& t) {
  std::uint64_t ts = 0;
  for (int i = 6; i >= 1; --i) ts = (ts << 8) | t[static_cast<std::size_t>(i)];
  return ts;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

SecretKey key_from_text(const std::string& text) {
  SecretKey key{};
  bool hex = text.size() == 64;
  for (std::size_t i = 0; hex && i < 32; ++i) {
    const int hi = hex_digit(text[2 * i]), lo = hex_digit(text[2 * i + 1]);
    hex = hi >= 0 && lo >= 0;
    key[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  if (hex) return key;
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text.data());
  return sha256({bytes, text.size()});
}

std::uint64_t signing_time_now() {
  using namespace std::chrono;
  constexpr std::int64_t kEpoch2015 = 1420070400;  // s since 1970
  const auto us = duration_cast<microseconds>(system_clock::now().time_since_epoch()).count() - kEpoch2015 * 1000000;
  return static_cast<std::uint64_t>(us / 10);
}

std::array<std::uint8_t, 6> signature_of(const SecretKey& key, std::span<const std::uint8_t> signed_part) {
  const auto digest = sha256(key, signed_part);
  std::array<std::uint8_t, 6> out{};
  std::copy_n(digest.begin(), 6, out.begin());
  return out;
}

Signer::Signer(const SecretKey& key, std::uint8_t link_id, SigningClock clock)
    : key_(key), link_id_(link_id), clock_(std::move(clock)) {}

SignatureBytes Signer::sign(std::span<const std::uint8_t> frame) {
  last_ = std::max(last_ + 1, clock_());
  SignatureBytes t{};
  t[0] = link_id_;
  for (int i = 0; i < 6; ++i) t[static_cast<std::size_t>(1 + i)] = static_cast<std::uint8_t>(last_ >> (8 * i));
  std::vector<std::uint8_t> part(frame.begin(), frame.end());
  part.insert(part.end(), t.begin(), t.begin() + 7);
  const auto sig = signature_of(key_, part);
  std::copy(sig.begin(), sig.end(), t.begin() + 7);
  return t;
}

Verifier::Verifier(const SecretKey& key, bool accept_unsigned) : key_(key), accept_unsigned_(accept_unsigned) {}

bool Verifier::verify(std::span<const std::uint8_t> frame, const SignatureBytes& t, std::uint8_t sysid,
                      std::uint8_t compid) {
  std::vector<std::uint8_t> part(frame.begin(), frame.end());
  part.insert(part.end(), t.begin(), t.begin() + 7);
  const auto sig = signature_of(key_, part);
  if (!std::equal(sig.begin(), sig.end(), t.begin() + 7)) return false;
  const auto stream = std::make_tuple(sysid, compid, t[0]);
  const std::uint64_t ts = timestamp_of(t);
  const auto it = last_.find(stream);
  if (it != last_.end() && ts <= it->second) return false;  // a replay, or out of order
  constexpr std::uint64_t kMinute = 60 * 100'000;        // timestamps count 10 us
  if (it == last_.end() && ts + kMinute < newest_) return false;  // an old recording on a "new" link
  last_[stream] = ts;
  newest_ = std::max(newest_, ts);
  return true;
}

}  // namespace swarmsweep::mavlink
