// Helpers shared by the MAVLink codec tests: bytes from hex, and the frames a parser takes.
#pragma once

#include "swarmsweep/mavlink/frame.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace swarmsweep::mavlink {

inline std::vector<std::uint8_t> hex(const std::string& s) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < s.size(); i += 2) out.push_back(static_cast<std::uint8_t>(std::stoi(s.substr(i, 2), nullptr, 16)));
  return out;
}

inline std::vector<Frame> parse(Parser& parser, const std::vector<std::uint8_t>& bytes) {
  std::vector<Frame> frames;
  parser.feed(bytes, [&](const Frame& f) { frames.push_back(f); });
  return frames;
}

}  // namespace swarmsweep::mavlink
