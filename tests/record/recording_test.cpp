// Recordings (issue 8): a run's recording decodes to exactly the frames the world produced, its
// last frame agrees with the run's metrics, and damaged files are refused with a clear error.
#include "support/short_recording.hpp"

#include <zlib.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace swarmsweep::record {
namespace {

using testing_support::short_run;

TEST(Recording, DecodesToTheFramesTheWorldProduced) {
  const auto run = short_run(300);
  const auto decoded = decode(run.bytes);
  EXPECT_EQ(decoded.header, run.expected.header);
  ASSERT_EQ(decoded.frames.size(), run.expected.frames.size());
  EXPECT_EQ(decoded, run.expected);
  // The frames carry what the run did: flight, sampling, broadcasts, hierarchy, counted cells.
  const auto& last = decoded.frames.back();
  EXPECT_EQ(last.step, 300);
  EXPECT_NE(last.uavs[3].x, decoded.frames.front().uavs[3].x);
  EXPECT_TRUE(last.uavs[0].flags & kAlive);
  EXPECT_TRUE(last.uavs[0].flags & kSampling);
  EXPECT_FALSE(last.uavs[0].flags & kBroadcast);
  EXPECT_TRUE(last.uavs[1].flags & kBroadcast);
  EXPECT_EQ(last.uavs[1].broadcast_range, 100);
  EXPECT_EQ(last.uavs[2].parent, 1);
  std::size_t counted = 0;
  for (const auto& f : decoded.frames) counted += f.counted_cells.size();
  EXPECT_GT(counted, 0u);
}

TEST(Recording, TheLastFrameHoldsTheRunsCoverage) {
  const auto run = short_run(300);
  const auto decoded = decode(run.bytes);
  std::vector<int> visits(decoded.header.inside.size(), 0);
  std::uint32_t covered = 0;
  for (const auto& f : decoded.frames) {
    for (auto c : f.counted_cells) covered += visits[static_cast<std::size_t>(c)]++ == 0;
  }
  EXPECT_EQ(covered, decoded.frames.back().covered_cells);
  EXPECT_DOUBLE_EQ(static_cast<double>(covered) / decoded.header.arena_cells, run.covered_fraction);
}

TEST(Recording, TheHeaderAloneDecodesAsTheWholeRecordingsDoes) {
  const auto run = short_run(300);
  EXPECT_EQ(decode_header(run.bytes), run.expected.header);
  // A header longer than the first piece inflated (a 300 m arena of 1 m cells: 90,000 cells).
  Recording big;
  big.header.agents = 2;
  big.header.nx = big.header.ny = 300;
  big.header.cell_m = 1;
  big.header.inside.assign(90000, 1);
  big.header.arena_cells = 90000;
  big.header.real_vehicles = {1};
  big.frames.resize(3);
  for (auto& f : big.frames) f.uavs.resize(2);
  const auto bytes = encode(big);
  ASSERT_GT(header_json(big.header).dump().size(), std::size_t{1} << 16);
  EXPECT_EQ(decode_header(bytes), big.header);
  EXPECT_EQ(decode(bytes).header, big.header);
  EXPECT_THROW(decode_header({}), RecordingError);
  auto cut = bytes;
  cut.resize(200);
  EXPECT_THROW(decode_header(cut), RecordingError);
}

TEST(Recording, DamagedBytesAreRefusedWithAReason) {
  auto bytes = short_run(50).bytes;
  EXPECT_THROW(decode({}), RecordingError);
  auto truncated = bytes;
  truncated.resize(truncated.size() / 2);
  EXPECT_THROW(decode(truncated), RecordingError);
  auto flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x40;  // gzip's CRC catches it
  EXPECT_THROW(decode(flipped), RecordingError);
  Recording not_ours;
  not_ours.header.agents = 1;
  auto other = encode(not_ours);
  EXPECT_NO_THROW(decode(other));
}

// gzip of `size` zero bytes after `prefix`, streamed (no buffer of that size).
std::vector<std::uint8_t> gzip_zeros(const std::string& prefix, std::size_t size) {
  z_stream z{};
  deflateInit2(&z, 1, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY);
  std::vector<std::uint8_t> out, chunk(1 << 20, 0), buffer(1 << 16);
  auto pump = [&](const std::uint8_t* data, std::size_t n, int flush) {
    z.next_in = const_cast<Bytef*>(data);
    z.avail_in = static_cast<uInt>(n);
    do {
      z.next_out = buffer.data();
      z.avail_out = static_cast<uInt>(buffer.size());
      deflate(&z, flush);
      out.insert(out.end(), buffer.data(), buffer.data() + (buffer.size() - z.avail_out));
    } while (z.avail_out == 0);
  };
  pump(reinterpret_cast<const std::uint8_t*>(prefix.data()), prefix.size(), Z_NO_FLUSH);
  for (std::size_t done = 0; done < size; done += chunk.size()) pump(chunk.data(), std::min(chunk.size(), size - done), Z_NO_FLUSH);
  pump(nullptr, 0, Z_FINISH);
  deflateEnd(&z);
  return out;
}

TEST(Recording, AHostileFileCannotExhaustMemory) {
  // A small file that inflates to 300 MiB is refused while inflating.
  const auto bomb = gzip_zeros("SWREC1\n", 300u << 20);
  EXPECT_LT(bomb.size(), 2u << 20);
  try {
    decode(bomb);
    FAIL() << "a 300 MiB stream was accepted";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("MiB uncompressed"), std::string::npos) << e.what();
  }
  // A header asking for two billion UAVs is refused before anything is allocated for them.
  Recording huge;
  huge.header.agents = 2'000'000'000;
  auto text = header_json(huge.header).dump();
  std::string raw = "SWREC1\n";
  raw.push_back(static_cast<char>(0x80 | (text.size() & 0x7F)));
  raw.push_back(static_cast<char>(text.size() >> 7));
  raw += text;
  raw += std::string(16, '\0');
  EXPECT_THROW(decode(gzip_zeros(raw, 0)), RecordingError);
}

TEST(Recording, QuantisationIsMillimetresAndTenthsOfMilliradians) {
  EXPECT_EQ(quantise(1.2345, kMetresPerUnit), 1235);
  EXPECT_EQ(quantise(-0.0004, kMetresPerUnit), 0);
  EXPECT_EQ(quantise(3.14159, kRadiansPerUnit), 31416);
  EXPECT_EQ(quantise(std::nan(""), kMetresPerUnit), 0);
  EXPECT_NEAR(yaw_of(31416), 3.1416, 1e-12);
}

// The reference: what quantise was, std::round and a clamp.
std::int32_t rounded(double value, double unit) {
  const double q = std::round(value / unit);
  if (!std::isfinite(q)) return 0;
  return static_cast<std::int32_t>(std::clamp(q, -2.0e9, 2.0e9));
}

TEST(Recording, QuantisationEqualsRoundingHalvesAwayFromZero) {
  const double edges[] = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994, -0.49999999999999994,
                          std::nextafter(0.5, 1.0), std::nextafter(-0.5, -1.0), 4503599627370495.5,
                          4503599627370496.0, -4503599627370497.0, 1.9999999995e9, 2.0000000005e9, -3e9, 1e300,
                          -1e300, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::denorm_min(), std::nan("")};
  for (const double x : edges) EXPECT_EQ(quantise(x, 1.0), rounded(x, 1.0)) << x;
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> metres(-500.0, 500.0);
  std::uniform_int_distribution<std::int64_t> halves(-8'000'000'000, 8'000'000'000);
  for (int k = 0; k < 200'000; ++k) {
    const double x = metres(random);
    ASSERT_EQ(quantise(x, kMetresPerUnit), rounded(x, kMetresPerUnit)) << x;
    ASSERT_EQ(quantise(x / 100, kRadiansPerUnit), rounded(x / 100, kRadiansPerUnit)) << x;
    const double half = static_cast<double>(halves(random)) / 2;  // exact halves, and whole numbers
    ASSERT_EQ(quantise(half, 1.0), rounded(half, 1.0)) << half;
  }
}

}  // namespace
}  // namespace swarmsweep::record
