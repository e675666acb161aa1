// Little-endian field writer and reader for MAVLink payloads. The reader zero-fills past the end,
// which is how a receiver restores the trailing zero bytes that a sender strips.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

namespace swarmsweep::mavlink {

class WireWriter {
 public:
  template <typename T>
  WireWriter& put(T value) {
    static_assert(std::is_arithmetic_v<T>);
    std::array<std::uint8_t, sizeof(T)> raw{};
    std::memcpy(raw.data(), &value, sizeof(T));  // the hosts we support are little-endian
    bytes_.insert(bytes_.end(), raw.begin(), raw.end());
    return *this;
  }
  template <typename T, std::size_t N>
  WireWriter& put(const std::array<T, N>& values) {
    for (const T& v : values) put(v);
    return *this;
  }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

class WireReader {
 public:
  explicit WireReader(const std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    static_assert(std::is_arithmetic_v<T>);
    std::array<std::uint8_t, sizeof(T)> raw{};
    for (std::size_t i = 0; i < sizeof(T); ++i, ++at_) raw[i] = at_ < bytes_.size() ? bytes_[at_] : 0;
    T value;
    std::memcpy(&value, raw.data(), sizeof(T));
    return value;
  }
  template <typename T, std::size_t N>
  std::array<T, N> get_array() {
    std::array<T, N> out{};
    for (T& v : out) v = get<T>();
    return out;
  }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t at_ = 0;
};

static_assert(std::endian::native == std::endian::little, "MAVLink fields are little-endian");

}  // namespace swarmsweep::mavlink
