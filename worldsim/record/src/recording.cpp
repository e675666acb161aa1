#include "swarmsweep/record/recording.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

namespace swarmsweep::record {

namespace {
constexpr char kMagic[] = "SWREC1\n";
constexpr std::size_t kMagicSize = sizeof kMagic - 1;
// Limits that keep a damaged or hostile file from exhausting memory: a 30,000-step run of 25 UAVs
// is about 4 MB uncompressed, and decodes to about 4 bytes per byte.
constexpr std::size_t kMaxRawBytes = 256u << 20;
constexpr int kMaxAgents = 10000;
constexpr std::size_t kMaxGridCells = 100'000'000;
// zlib's fastest level: a quarter of level 6's time for files about a fifth larger (a 7,500-step
// run of 25 UAVs: 14 against 56 ms, 391 against 323 kB). At 6, compressing was a sixth of a run.
constexpr int kGzipLevel = 1;

}  // namespace

class Writer {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    out.insert(out.end(), p, p + n);
  }
  void byte(std::uint8_t b) { out.push_back(b); }
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      out.push_back(static_cast<std::uint8_t>(v | 0x80));
      v >>= 7;
    }
    out.push_back(static_cast<std::uint8_t>(v));
  }
  void signed_varint(std::int64_t v) {  // zigzag
    varint((static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63));
  }
  std::vector<std::uint8_t> out;
};

namespace {
class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& in) : in_(in) {}
  std::uint8_t byte() {
    if (pos_ >= in_.size()) throw RecordingError("recording: truncated");
    return in_[pos_++];
  }
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      const std::uint8_t b = byte();
      v |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if (!(b & 0x80)) return v;
    }
    throw RecordingError("recording: bad varint");
  }
  std::int64_t signed_varint() {
    const std::uint64_t v = varint();
    return static_cast<std::int64_t>(v >> 1) ^ -static_cast<std::int64_t>(v & 1);
  }
  std::int32_t int32_delta(std::int32_t previous) {
    const std::int64_t d = signed_varint();
    if (d < -(std::int64_t{1} << 33) || d > (std::int64_t{1} << 33)) throw RecordingError("recording: value out of range");
    const std::int64_t v = previous + d;
    if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max()) {
      throw RecordingError("recording: value out of range");
    }
    return static_cast<std::int32_t>(v);
  }
  std::string string(std::size_t n) {
    if (n > in_.size() - pos_) throw RecordingError("recording: truncated");
    std::string s(reinterpret_cast<const char*>(in_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  std::size_t count(std::size_t limit) {  // a length, bounded so bad data cannot exhaust memory
    const std::uint64_t n = varint();
    if (n > limit) throw RecordingError("recording: implausible count " + std::to_string(n));
    return static_cast<std::size_t>(n);
  }
  bool done() const { return pos_ == in_.size(); }

 private:
  const std::vector<std::uint8_t>& in_;
  std::size_t pos_ = 0;
};

std::vector<std::uint8_t> gzip(const std::vector<std::uint8_t>& raw) {
  z_stream z{};
  if (deflateInit2(&z, kGzipLevel, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw RecordingError("zlib: deflateInit2 failed");
  std::vector<std::uint8_t> out(deflateBound(&z, raw.size()) + 32);
  z.next_in = const_cast<Bytef*>(raw.data());
  z.avail_in = static_cast<uInt>(raw.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw RecordingError("zlib: deflate failed");
  return out;
}

// The whole stream, or (stop_after) at least its first stop_after bytes when it has them.
std::vector<std::uint8_t> gunzip(const std::vector<std::uint8_t>& packed,
                                 std::size_t stop_after = std::numeric_limits<std::size_t>::max()) {
  z_stream z{};
  if (inflateInit2(&z, 15 + 16) != Z_OK) throw RecordingError("zlib: inflateInit2 failed");
  std::vector<std::uint8_t> out;
  std::uint8_t chunk[1 << 16];
  z.next_in = const_cast<Bytef*>(packed.data());
  z.avail_in = static_cast<uInt>(packed.size());
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    z.next_out = chunk;
    z.avail_out = sizeof chunk;
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      inflateEnd(&z);
      throw RecordingError("recording: not a gzip stream, or a damaged one");
    }
    out.insert(out.end(), chunk, chunk + (sizeof chunk - z.avail_out));
    if (out.size() >= stop_after) break;
    if (out.size() > kMaxRawBytes) {
      inflateEnd(&z);
      throw RecordingError("recording: more than " + std::to_string(kMaxRawBytes >> 20) + " MiB uncompressed");
    }
    if (rc == Z_OK && z.avail_in == 0 && z.avail_out != 0) {
      inflateEnd(&z);
      throw RecordingError("recording: truncated");
    }
  }
  inflateEnd(&z);
  return out;
}
}  // namespace

std::int32_t quantise(double value, double unit) {
  const double x = value / unit;
  // std::round without its call (four per UAV per step): below 2^52 the part after the point is
  // exactly x - trunc(x), and halves go away from zero.
  if (std::abs(x) < 4503599627370496.0) {
    const auto t = static_cast<std::int64_t>(x);
    const double fraction = x - static_cast<double>(t);
    const std::int64_t q = t + (fraction >= 0.5) - (fraction <= -0.5);
    return static_cast<std::int32_t>(std::clamp<std::int64_t>(q, -2'000'000'000, 2'000'000'000));
  }
  const double q = std::round(x);
  if (!std::isfinite(q)) return 0;
  return static_cast<std::int32_t>(std::clamp(q, -2.0e9, 2.0e9));
}

std::uint8_t range_units(double metres) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(metres / kRangeMetresPerUnit), 1L, 255L));
}

double yaw_of(std::int32_t units) { return units * kRadiansPerUnit; }

nlohmann::json header_json(const Header& h) {
  nlohmann::json inside = nlohmann::json::array();
  for (auto v : h.inside) inside.push_back(v);
  nlohmann::json j = {{"format", "swarmsweep recording 1"},
          {"agents", h.agents},
          {"period_s", h.period_s},
          {"approach", h.approach},
          {"seed", h.seed},
          {"arena", h.arena},
          {"grid", {{"nx", h.nx}, {"ny", h.ny}, {"origin", {h.origin_x, h.origin_y}}, {"cell_m", h.cell_m},
                    {"inside", inside}, {"arena_cells", h.arena_cells}}},
          {"units", {{"position_m", kMetresPerUnit}, {"yaw_rad", kRadiansPerUnit}, {"range_m", kRangeMetresPerUnit}}}};
  if (!h.real_vehicles.empty()) j["real_vehicles"] = h.real_vehicles;  // absent in all-simulated runs
  return j;
}

Header header_from_json(const nlohmann::json& j) {
  try {
    Header h;
    h.agents = j.at("agents");
    h.period_s = j.at("period_s");
    h.approach = j.at("approach");
    h.seed = j.at("seed");
    h.arena = j.at("arena").get<std::vector<std::array<double, 2>>>();
    const auto& g = j.at("grid");
    h.nx = g.at("nx");
    h.ny = g.at("ny");
    h.origin_x = g.at("origin").at(0);
    h.origin_y = g.at("origin").at(1);
    h.cell_m = g.at("cell_m");
    h.inside = g.at("inside").get<std::vector<std::uint8_t>>();
    h.arena_cells = g.at("arena_cells");
    if (j.contains("real_vehicles")) h.real_vehicles = j.at("real_vehicles").get<std::vector<int>>();
    if (h.agents < 0 || h.agents > kMaxAgents || h.nx < 0 || h.ny < 0 ||
        static_cast<std::size_t>(h.nx) * static_cast<std::size_t>(h.ny) > kMaxGridCells ||
        h.inside.size() != static_cast<std::size_t>(h.nx) * static_cast<std::size_t>(h.ny)) {
      throw RecordingError("recording: inconsistent header");
    }
    return h;
  } catch (const nlohmann::json::exception& e) {
    throw RecordingError(std::string("recording: bad header: ") + e.what());
  }
}

Encoder::Encoder(const Header& header) : writer_(std::make_unique<Writer>()), previous_(static_cast<std::size_t>(header.agents)) {
  writer_->bytes(kMagic, kMagicSize);
  const std::string text = header_json(header).dump();
  writer_->varint(text.size());
  writer_->bytes(text.data(), text.size());
}

Encoder::~Encoder() = default;

void Encoder::add(const Frame& f) {
  auto& w = *writer_;
  if (f.uavs.size() != previous_.size()) throw RecordingError("recording: a frame has the wrong number of UAVs");
  w.signed_varint(f.step - previous_step_);
  w.signed_varint(static_cast<std::int64_t>(f.covered_cells) - previous_covered_);
  previous_step_ = f.step;
  previous_covered_ = f.covered_cells;
  for (std::size_t i = 0; i < f.uavs.size(); ++i) {
    const auto& u = f.uavs[i];
    auto& p = previous_[i];
    w.signed_varint(std::int64_t{u.x} - p.x);
    w.signed_varint(std::int64_t{u.y} - p.y);
    w.signed_varint(std::int64_t{u.z} - p.z);
    w.signed_varint(std::int64_t{u.yaw} - p.yaw);
    w.byte(u.flags);
    if (u.flags & kBroadcast) w.byte(u.broadcast_range);
    w.signed_varint(std::int64_t{u.parent} - p.parent);
    p = u;
  }
  w.varint(f.counted_cells.size());
  std::int32_t previous_cell = 0;
  for (auto c : f.counted_cells) {
    w.signed_varint(std::int64_t{c} - previous_cell);
    previous_cell = c;
  }
  ++frames_;
}

std::vector<std::uint8_t> Encoder::finish() const { return gzip(writer_->out); }

std::vector<std::uint8_t> encode(const Recording& r) {
  Encoder e(r.header);
  for (const auto& f : r.frames) e.add(f);
  return e.finish();
}

namespace {
// The magic, from the start of the uncompressed bytes.
void skip_magic(Reader& r, const std::vector<std::uint8_t>& raw) {
  if (raw.size() < kMagicSize || std::memcmp(raw.data(), kMagic, kMagicSize) != 0) {
    throw RecordingError("recording: not a swarmsweep recording (bad magic)");
  }
  for (std::size_t i = 0; i < kMagicSize; ++i) r.byte();
}

// The magic and the header; a header longer than max_bytes is implausible.
Header read_header(Reader& r, const std::vector<std::uint8_t>& raw, std::size_t max_bytes) {
  skip_magic(r, raw);
  const auto header_size = r.count(max_bytes);
  try {
    return header_from_json(nlohmann::json::parse(r.string(header_size)));
  } catch (const nlohmann::json::exception& e) {
    throw RecordingError(std::string("recording: bad header: ") + e.what());
  }
}
}  // namespace

Header decode_header(const std::vector<std::uint8_t>& bytes) {
  // Inflate a first piece; if the header is longer than that, inflate as much as it says.
  constexpr std::size_t kFirst = 1 << 16;
  auto raw = gunzip(bytes, kFirst);
  if (raw.size() >= kFirst) {
    Reader probe(raw);
    skip_magic(probe, raw);
    const std::size_t needed = kMagicSize + 10 + probe.count(kMaxRawBytes);
    if (needed > raw.size()) raw = gunzip(bytes, needed);
  }
  Reader r(raw);
  return read_header(r, raw, kMaxRawBytes);
}

Recording decode(const std::vector<std::uint8_t>& bytes) {
  const auto raw = gunzip(bytes);
  Reader r(raw);
  Recording out;
  out.header = read_header(r, raw, raw.size());
  const auto agents = static_cast<std::size_t>(out.header.agents);
  const std::size_t grid_cells = out.header.inside.size();
  std::vector<UavFrame> previous(agents);
  Frame f;
  while (!r.done()) {
    const std::int64_t step_delta = r.signed_varint();
    if (step_delta < 0 || step_delta > (std::int64_t{1} << 40)) throw RecordingError("recording: steps out of order");
    f.step += step_delta;
    f.covered_cells = static_cast<std::uint32_t>(r.int32_delta(static_cast<std::int32_t>(f.covered_cells)));
    f.uavs.resize(agents);
    for (std::size_t i = 0; i < agents; ++i) {
      auto& u = f.uavs[i];
      const auto& p = previous[i];
      u.x = r.int32_delta(p.x);
      u.y = r.int32_delta(p.y);
      u.z = r.int32_delta(p.z);
      u.yaw = r.int32_delta(p.yaw);
      u.flags = r.byte();
      u.broadcast_range = (u.flags & kBroadcast) ? r.byte() : 0;
      u.parent = r.int32_delta(p.parent);
      previous[i] = u;
    }
    f.counted_cells.resize(r.count(raw.size()));
    std::int32_t cell = 0;
    for (auto& c : f.counted_cells) {
      cell = r.int32_delta(cell);
      if (cell < 0 || static_cast<std::size_t>(cell) >= grid_cells) throw RecordingError("recording: cell out of the grid");
      c = cell;
    }
    out.frames.push_back(f);
  }
  return out;
}

void write_file(const std::filesystem::path& file, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw RecordingError("cannot write " + file.string());
}

Recording read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RecordingError("cannot read " + file.string());
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return decode(bytes);
}

}  // namespace swarmsweep::record
