// The MAVLink common-dialect messages the autopilot backend speaks (REFERENCE.md, MAVLink).
// Fields are declared in wire order: by type size (8, 4, 2, 1 bytes), extensions last.
// Each message packs to its full payload and unpacks from a payload of any length (zero-filled).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmsweep::mavlink {

using Payload = std::vector<std::uint8_t>;

struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr std::uint8_t kCrcExtra = 50;
  static constexpr std::size_t kLength = 9;
  std::uint32_t custom_mode = 0;
  std::uint8_t type = 0, autopilot = 0, base_mode = 0, system_status = 0, mavlink_version = 3;
};

struct SysStatus {
  static constexpr std::uint32_t kId = 1;
  static constexpr std::uint8_t kCrcExtra = 124;
  static constexpr std::size_t kLength = 43;  // 31 + extensions
  std::uint32_t sensors_present = 0, sensors_enabled = 0, sensors_health = 0;
  std::uint16_t load = 0, voltage_battery = 0;
  std::int16_t current_battery = 0;
  std::uint16_t drop_rate_comm = 0, errors_comm = 0, errors_count1 = 0, errors_count2 = 0, errors_count3 = 0,
                errors_count4 = 0;
  std::int8_t battery_remaining = 0;
  std::uint32_t sensors_present_extended = 0, sensors_enabled_extended = 0, sensors_health_extended = 0;  // extensions
};
constexpr std::uint32_t kSensorPrearmCheck = 0x10000000;  // MAV_SYS_STATUS_PREARM_CHECK

struct SetMode {
  static constexpr std::uint32_t kId = 11;
  static constexpr std::uint8_t kCrcExtra = 89;
  static constexpr std::size_t kLength = 6;
  std::uint32_t custom_mode = 0;
  std::uint8_t target_system = 0, base_mode = 0;
};

struct Attitude {
  static constexpr std::uint32_t kId = 30;
  static constexpr std::uint8_t kCrcExtra = 39;
  static constexpr std::size_t kLength = 28;
  std::uint32_t time_boot_ms = 0;
  float roll = 0, pitch = 0, yaw = 0, rollspeed = 0, pitchspeed = 0, yawspeed = 0;
};

struct LocalPositionNed {
  static constexpr std::uint32_t kId = 32;
  static constexpr std::uint8_t kCrcExtra = 185;
  static constexpr std::size_t kLength = 28;
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0;
};

struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr std::uint8_t kCrcExtra = 152;
  static constexpr std::size_t kLength = 33;
  std::array<float, 7> param{};
  std::uint16_t command = 0;
  std::uint8_t target_system = 0, target_component = 0, confirmation = 0;
};

struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr std::uint8_t kCrcExtra = 143;
  static constexpr std::size_t kLength = 10;  // 3 + extensions
  std::uint16_t command = 0;
  std::uint8_t result = 0;
  std::uint8_t progress = 0;  // extensions
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0, target_component = 0;
};

struct SetPositionTargetLocalNed {
  static constexpr std::uint32_t kId = 84;
  static constexpr std::uint8_t kCrcExtra = 143;
  static constexpr std::size_t kLength = 53;
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0, afx = 0, afy = 0, afz = 0, yaw = 0, yaw_rate = 0;
  std::uint16_t type_mask = 0;
  std::uint8_t target_system = 0, target_component = 0, coordinate_frame = 0;
};

struct PositionTargetLocalNed {
  static constexpr std::uint32_t kId = 85;
  static constexpr std::uint8_t kCrcExtra = 140;
  static constexpr std::size_t kLength = 51;
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0, afx = 0, afy = 0, afz = 0, yaw = 0, yaw_rate = 0;
  std::uint16_t type_mask = 0;
  std::uint8_t coordinate_frame = 0;
};

struct DistanceSensor {
  static constexpr std::uint32_t kId = 132;
  static constexpr std::uint8_t kCrcExtra = 85;
  static constexpr std::size_t kLength = 39;  // 14 + extensions
  std::uint32_t time_boot_ms = 0;
  std::uint16_t min_distance = 0, max_distance = 0, current_distance = 0;  // cm
  std::uint8_t type = 0, id = 0, orientation = 0, covariance = 0;
  float horizontal_fov = 0, vertical_fov = 0;  // extensions
  std::array<float, 4> quaternion{};
  std::uint8_t signal_quality = 0;
};

struct Altitude {
  static constexpr std::uint32_t kId = 141;
  static constexpr std::uint8_t kCrcExtra = 47;
  static constexpr std::size_t kLength = 32;
  std::uint64_t time_usec = 0;
  float altitude_monotonic = 0, altitude_amsl = 0, altitude_local = 0, altitude_relative = 0, altitude_terrain = 0,
        bottom_clearance = 0;
};

struct EkfStatusReport {  // ardupilotmega dialect
  static constexpr std::uint32_t kId = 193;
  static constexpr std::uint8_t kCrcExtra = 71;
  static constexpr std::size_t kLength = 26;  // 22 + extensions
  float velocity_variance = 0, pos_horiz_variance = 0, pos_vert_variance = 0, compass_variance = 0,
        terrain_alt_variance = 0;
  std::uint16_t flags = 0;
  float airspeed_variance = 0;  // extensions
};
namespace ekf {
constexpr std::uint16_t kPosHorizAbs = 0x10, kConstPosMode = 0x80, kPredPosHorizAbs = 0x200;
}

struct ExtendedSysState {
  static constexpr std::uint32_t kId = 245;
  static constexpr std::uint8_t kCrcExtra = 130;
  static constexpr std::size_t kLength = 2;
  std::uint8_t vtol_state = 0, landed_state = 0;
};

struct StatusText {
  static constexpr std::uint32_t kId = 253;
  static constexpr std::uint8_t kCrcExtra = 83;
  static constexpr std::size_t kLength = 54;  // 51 + extensions
  std::uint8_t severity = 0;
  std::array<char, 50> text{};  // not terminated when all 50 are used
  std::uint16_t id = 0;         // extensions
  std::uint8_t chunk_seq = 0;
};
std::string text_of(const StatusText& m);

// Full payloads, before the trailing zeros are stripped (that is the frame's job).
Payload pack(const Heartbeat& m);
Payload pack(const SysStatus& m);
Payload pack(const SetMode& m);
Payload pack(const Attitude& m);
Payload pack(const LocalPositionNed& m);
Payload pack(const CommandLong& m);
Payload pack(const CommandAck& m);
Payload pack(const SetPositionTargetLocalNed& m);
Payload pack(const PositionTargetLocalNed& m);
Payload pack(const DistanceSensor& m);
Payload pack(const Altitude& m);
Payload pack(const EkfStatusReport& m);
Payload pack(const ExtendedSysState& m);
Payload pack(const StatusText& m);

template <typename M>
M unpack(const Payload& payload);

// CRC_EXTRA of a message id this codec decodes, or nothing.
std::optional<std::uint8_t> crc_extra(std::uint32_t msgid);
// CRC_EXTRA of any message of the common and ardupilotmega dialects (crc_extra_table.cpp), so that
// frames the backend does not decode are still checked and skipped whole; or nothing.
std::optional<std::uint8_t> dialect_crc_extra(std::uint32_t msgid);
// The CRC_EXTRA a frame of `msgid` is checked with: the codec's own, else its dialect's.
inline std::optional<std::uint8_t> frame_crc_extra(std::uint32_t msgid) {
  const auto own = crc_extra(msgid);
  return own ? own : dialect_crc_extra(msgid);
}

// Commands, frames and masks used by the backend.
namespace command {
constexpr std::uint16_t kNavTakeoff = 22;
constexpr std::uint16_t kDoSetMode = 176;
constexpr std::uint16_t kComponentArmDisarm = 400;
constexpr std::uint16_t kSetMessageInterval = 511;
constexpr std::uint16_t kNavLand = 21;
}  // namespace command
namespace frame {
constexpr std::uint8_t kLocalNed = 1, kBodyNed = 8, kBodyOffsetNed = 9, kBodyFrd = 12;
}
constexpr std::uint16_t kMaskVelocityAndYawRate = 0x05C7;  // ignore position, acceleration, yaw
constexpr std::uint16_t kMaskVelocityXyPositionZYawRate = 0x05E3;  // ignore x, y, vz, acceleration, yaw
constexpr std::uint8_t kResultAccepted = 0, kResultTemporarilyRejected = 1, kResultDenied = 2,
                       kResultUnsupported = 3, kResultFailed = 4, kResultInProgress = 5;

}  // namespace swarmsweep::mavlink
