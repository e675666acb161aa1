// A run's recording: every UAV's state at every world step, plus the cells each step counted, so
// that a finished run can be watched again (monitor --replay) down to its coverage. Quantised
// (mm, 0.1 mrad, dm), delta-coded as varints and gzip-compressed: recording.bin.gz in the run
// folder, also readable with Python's gzip (format in docs/RECORDING.md).
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarmsweep::record {

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Units of the quantised fields.
inline constexpr double kMetresPerUnit = 0.001;
inline constexpr double kRadiansPerUnit = 0.0001;
inline constexpr double kRangeMetresPerUnit = 0.1;

enum UavFlags : std::uint8_t { kAlive = 1, kSampling = 2, kBroadcast = 4 };

struct UavFrame {
  std::int32_t x = 0, y = 0, z = 0;  // world frame, mm
  std::int32_t yaw = 0;              // world frame, 0.1 mrad, in (-pi, pi]
  std::uint8_t flags = 0;            // UavFlags
  std::uint8_t broadcast_range = 0;  // dm, the largest broadcast of the step (0 = none)
  std::int32_t parent = -1;          // SoNS parent reported by the controller
  bool operator==(const UavFrame&) const = default;
};

struct Frame {
  std::int64_t step = 0;  // world step after the advance
  std::uint32_t covered_cells = 0;
  std::vector<UavFrame> uavs;
  std::vector<std::int32_t> counted_cells;  // row-major grid indices counted in this step
  bool operator==(const Frame&) const = default;
};

// What stays the same through the run: the arena and the coverage grid it is counted on.
struct Header {
  int agents = 0;
  double period_s = 0;
  std::string approach;
  std::uint64_t seed = 0;
  std::vector<std::array<double, 2>> arena;  // vertices, counter-clockwise
  int nx = 0, ny = 0;
  double origin_x = 0, origin_y = 0, cell_m = 0;
  std::vector<std::uint8_t> inside;  // nx*ny, 1 = an arena cell
  std::uint32_t arena_cells = 0;
  std::vector<int> real_vehicles;  // hardware in the loop: the UAVs flown by real autopilots
  bool operator==(const Header&) const = default;
};

struct Recording {
  Header header;
  std::vector<Frame> frames;
  bool operator==(const Recording&) const = default;
};

nlohmann::json header_json(const Header& h);
Header header_from_json(const nlohmann::json& j);

class Writer;

// Builds the compressed bytes frame by frame, as the run goes (a few bytes per UAV and step).
class Encoder {
 public:
  explicit Encoder(const Header& header);
  ~Encoder();
  void add(const Frame& frame);
  std::size_t frames() const { return frames_; }
  std::vector<std::uint8_t> finish() const;  // gzip of everything added so far

 private:
  std::unique_ptr<Writer> writer_;
  std::vector<UavFrame> previous_;
  std::int64_t previous_step_ = 0, previous_covered_ = 0;
  std::size_t frames_ = 0;
};

// The compressed bytes of a recording, and back. decode throws RecordingError on bad data.
std::vector<std::uint8_t> encode(const Recording& r);
Recording decode(const std::vector<std::uint8_t>& bytes);
// Only the header, inflating no more than it needs (the frames can be megabytes).
Header decode_header(const std::vector<std::uint8_t>& bytes);

void write_file(const std::filesystem::path& file, const std::vector<std::uint8_t>& bytes);
Recording read_file(const std::filesystem::path& file);

inline constexpr const char* kFileName = "recording.bin.gz";

std::int32_t quantise(double value, double unit);
// A broadcast's range in kRangeMetresPerUnit, 1..255 (0 means no broadcast).
std::uint8_t range_units(double metres);
double yaw_of(std::int32_t units);  // radians

}  // namespace swarmsweep::record
