// CRC-16/MCRF4XX, the MAVLink checksum (reflected polynomial 0x8408, init 0xFFFF, no final xor).
#pragma once

#include <cstddef>
#include <cstdint>

namespace swarmsweep::mavlink {

constexpr std::uint16_t kCrcInit = 0xFFFF;

constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t t = byte ^ static_cast<std::uint8_t>(crc & 0xFF);
  t ^= static_cast<std::uint8_t>(t << 4);
  return static_cast<std::uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
}

constexpr std::uint16_t crc_calculate(const std::uint8_t* data, std::size_t n, std::uint16_t crc = kCrcInit) {
  for (std::size_t i = 0; i < n; ++i) crc = crc_accumulate(data[i], crc);
  return crc;
}

}  // namespace swarmsweep::mavlink
