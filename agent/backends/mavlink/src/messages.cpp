#include "swarmsweep/mavlink/messages.hpp"

#include "swarmsweep/mavlink/wire.hpp"

namespace swarmsweep::mavlink {

Payload pack(const Heartbeat& m) {
  return WireWriter{}.put(m.custom_mode).put(m.type).put(m.autopilot).put(m.base_mode).put(m.system_status)
      .put(m.mavlink_version).take();
}
template <>
Heartbeat unpack(const Payload& p) {
  WireReader r(p);
  Heartbeat m;
  m.custom_mode = r.get<std::uint32_t>();
  m.type = r.get<std::uint8_t>();
  m.autopilot = r.get<std::uint8_t>();
  m.base_mode = r.get<std::uint8_t>();
  m.system_status = r.get<std::uint8_t>();
  m.mavlink_version = r.get<std::uint8_t>();
  return m;
}

Payload pack(const SysStatus& m) {
  return WireWriter{}.put(m.sensors_present).put(m.sensors_enabled).put(m.sensors_health).put(m.load)
      .put(m.voltage_battery).put(m.current_battery).put(m.drop_rate_comm).put(m.errors_comm).put(m.errors_count1)
      .put(m.errors_count2).put(m.errors_count3).put(m.errors_count4).put(m.battery_remaining)
      .put(m.sensors_present_extended).put(m.sensors_enabled_extended).put(m.sensors_health_extended).take();
}
template <>
SysStatus unpack(const Payload& p) {
  WireReader r(p);
  SysStatus m;
  m.sensors_present = r.get<std::uint32_t>();
  m.sensors_enabled = r.get<std::uint32_t>();
  m.sensors_health = r.get<std::uint32_t>();
  m.load = r.get<std::uint16_t>();
  m.voltage_battery = r.get<std::uint16_t>();
  m.current_battery = r.get<std::int16_t>();
  for (std::uint16_t* f : {&m.drop_rate_comm, &m.errors_comm, &m.errors_count1, &m.errors_count2, &m.errors_count3,
                           &m.errors_count4}) {
    *f = r.get<std::uint16_t>();
  }
  m.battery_remaining = r.get<std::int8_t>();
  m.sensors_present_extended = r.get<std::uint32_t>();
  m.sensors_enabled_extended = r.get<std::uint32_t>();
  m.sensors_health_extended = r.get<std::uint32_t>();
  return m;
}

Payload pack(const SetMode& m) { return WireWriter{}.put(m.custom_mode).put(m.target_system).put(m.base_mode).take(); }
template <>
SetMode unpack(const Payload& p) {
  WireReader r(p);
  SetMode m;
  m.custom_mode = r.get<std::uint32_t>();
  m.target_system = r.get<std::uint8_t>();
  m.base_mode = r.get<std::uint8_t>();
  return m;
}

Payload pack(const Attitude& m) {
  return WireWriter{}.put(m.time_boot_ms).put(m.roll).put(m.pitch).put(m.yaw).put(m.rollspeed).put(m.pitchspeed)
      .put(m.yawspeed).take();
}
template <>
Attitude unpack(const Payload& p) {
  WireReader r(p);
  Attitude m;
  m.time_boot_ms = r.get<std::uint32_t>();
  for (float* f : {&m.roll, &m.pitch, &m.yaw, &m.rollspeed, &m.pitchspeed, &m.yawspeed}) *f = r.get<float>();
  return m;
}

Payload pack(const LocalPositionNed& m) {
  return WireWriter{}.put(m.time_boot_ms).put(m.x).put(m.y).put(m.z).put(m.vx).put(m.vy).put(m.vz).take();
}
template <>
LocalPositionNed unpack(const Payload& p) {
  WireReader r(p);
  LocalPositionNed m;
  m.time_boot_ms = r.get<std::uint32_t>();
  for (float* f : {&m.x, &m.y, &m.z, &m.vx, &m.vy, &m.vz}) *f = r.get<float>();
  return m;
}

Payload pack(const CommandLong& m) {
  return WireWriter{}.put(m.param).put(m.command).put(m.target_system).put(m.target_component).put(m.confirmation)
      .take();
}
template <>
CommandLong unpack(const Payload& p) {
  WireReader r(p);
  CommandLong m;
  m.param = r.get_array<float, 7>();
  m.command = r.get<std::uint16_t>();
  m.target_system = r.get<std::uint8_t>();
  m.target_component = r.get<std::uint8_t>();
  m.confirmation = r.get<std::uint8_t>();
  return m;
}

Payload pack(const CommandAck& m) {
  return WireWriter{}.put(m.command).put(m.result).put(m.progress).put(m.result_param2).put(m.target_system)
      .put(m.target_component).take();
}
template <>
CommandAck unpack(const Payload& p) {
  WireReader r(p);
  CommandAck m;
  m.command = r.get<std::uint16_t>();
  m.result = r.get<std::uint8_t>();
  m.progress = r.get<std::uint8_t>();
  m.result_param2 = r.get<std::int32_t>();
  m.target_system = r.get<std::uint8_t>();
  m.target_component = r.get<std::uint8_t>();
  return m;
}

namespace {
template <typename M>
WireWriter& put_target_fields(WireWriter& w, const M& m) {
  return w.put(m.time_boot_ms).put(m.x).put(m.y).put(m.z).put(m.vx).put(m.vy).put(m.vz).put(m.afx).put(m.afy)
      .put(m.afz).put(m.yaw).put(m.yaw_rate).put(m.type_mask);
}
template <typename M>
void get_target_fields(WireReader& r, M& m) {
  m.time_boot_ms = r.get<std::uint32_t>();
  for (float* f : {&m.x, &m.y, &m.z, &m.vx, &m.vy, &m.vz, &m.afx, &m.afy, &m.afz, &m.yaw, &m.yaw_rate}) *f = r.get<float>();
  m.type_mask = r.get<std::uint16_t>();
}
}  // namespace

Payload pack(const SetPositionTargetLocalNed& m) {
  WireWriter w;
  return put_target_fields(w, m).put(m.target_system).put(m.target_component).put(m.coordinate_frame).take();
}
template <>
SetPositionTargetLocalNed unpack(const Payload& p) {
  WireReader r(p);
  SetPositionTargetLocalNed m;
  get_target_fields(r, m);
  m.target_system = r.get<std::uint8_t>();
  m.target_component = r.get<std::uint8_t>();
  m.coordinate_frame = r.get<std::uint8_t>();
  return m;
}

Payload pack(const PositionTargetLocalNed& m) {
  WireWriter w;
  return put_target_fields(w, m).put(m.coordinate_frame).take();
}
template <>
PositionTargetLocalNed unpack(const Payload& p) {
  WireReader r(p);
  PositionTargetLocalNed m;
  get_target_fields(r, m);
  m.coordinate_frame = r.get<std::uint8_t>();
  return m;
}

Payload pack(const DistanceSensor& m) {
  return WireWriter{}.put(m.time_boot_ms).put(m.min_distance).put(m.max_distance).put(m.current_distance).put(m.type)
      .put(m.id).put(m.orientation).put(m.covariance).put(m.horizontal_fov).put(m.vertical_fov).put(m.quaternion)
      .put(m.signal_quality).take();
}
template <>
DistanceSensor unpack(const Payload& p) {
  WireReader r(p);
  DistanceSensor m;
  m.time_boot_ms = r.get<std::uint32_t>();
  m.min_distance = r.get<std::uint16_t>();
  m.max_distance = r.get<std::uint16_t>();
  m.current_distance = r.get<std::uint16_t>();
  m.type = r.get<std::uint8_t>();
  m.id = r.get<std::uint8_t>();
  m.orientation = r.get<std::uint8_t>();
  m.covariance = r.get<std::uint8_t>();
  m.horizontal_fov = r.get<float>();
  m.vertical_fov = r.get<float>();
  m.quaternion = r.get_array<float, 4>();
  m.signal_quality = r.get<std::uint8_t>();
  return m;
}

Payload pack(const Altitude& m) {
  return WireWriter{}.put(m.time_usec).put(m.altitude_monotonic).put(m.altitude_amsl).put(m.altitude_local)
      .put(m.altitude_relative).put(m.altitude_terrain).put(m.bottom_clearance).take();
}
template <>
Altitude unpack(const Payload& p) {
  WireReader r(p);
  Altitude m;
  m.time_usec = r.get<std::uint64_t>();
  for (float* f : {&m.altitude_monotonic, &m.altitude_amsl, &m.altitude_local, &m.altitude_relative, &m.altitude_terrain,
                   &m.bottom_clearance}) {
    *f = r.get<float>();
  }
  return m;
}

Payload pack(const EkfStatusReport& m) {
  return WireWriter{}.put(m.velocity_variance).put(m.pos_horiz_variance).put(m.pos_vert_variance).put(m.compass_variance)
      .put(m.terrain_alt_variance).put(m.flags).put(m.airspeed_variance).take();
}
template <>
EkfStatusReport unpack(const Payload& p) {
  WireReader r(p);
  EkfStatusReport m;
  for (float* f : {&m.velocity_variance, &m.pos_horiz_variance, &m.pos_vert_variance, &m.compass_variance,
                   &m.terrain_alt_variance}) {
    *f = r.get<float>();
  }
  m.flags = r.get<std::uint16_t>();
  m.airspeed_variance = r.get<float>();
  return m;
}

Payload pack(const StatusText& m) {
  return WireWriter{}.put(m.severity).put(m.text).put(m.id).put(m.chunk_seq).take();
}
template <>
StatusText unpack(const Payload& p) {
  WireReader r(p);
  StatusText m;
  m.severity = r.get<std::uint8_t>();
  m.text = r.get_array<char, 50>();
  m.id = r.get<std::uint16_t>();
  m.chunk_seq = r.get<std::uint8_t>();
  return m;
}

std::string text_of(const StatusText& m) {
  std::string s(m.text.data(), m.text.size());
  if (const auto end = s.find('\0'); end != std::string::npos) s.resize(end);
  return s;
}

Payload pack(const ExtendedSysState& m) { return WireWriter{}.put(m.vtol_state).put(m.landed_state).take(); }
template <>
ExtendedSysState unpack(const Payload& p) {
  WireReader r(p);
  ExtendedSysState m;
  m.vtol_state = r.get<std::uint8_t>();
  m.landed_state = r.get<std::uint8_t>();
  return m;
}

std::optional<std::uint8_t> crc_extra(std::uint32_t msgid) {
  switch (msgid) {
    case Heartbeat::kId: return Heartbeat::kCrcExtra;
    case SysStatus::kId: return SysStatus::kCrcExtra;
    case EkfStatusReport::kId: return EkfStatusReport::kCrcExtra;
    case StatusText::kId: return StatusText::kCrcExtra;
    case SetMode::kId: return SetMode::kCrcExtra;
    case Attitude::kId: return Attitude::kCrcExtra;
    case LocalPositionNed::kId: return LocalPositionNed::kCrcExtra;
    case CommandLong::kId: return CommandLong::kCrcExtra;
    case CommandAck::kId: return CommandAck::kCrcExtra;
    case SetPositionTargetLocalNed::kId: return SetPositionTargetLocalNed::kCrcExtra;
    case PositionTargetLocalNed::kId: return PositionTargetLocalNed::kCrcExtra;
    case DistanceSensor::kId: return DistanceSensor::kCrcExtra;
    case Altitude::kId: return Altitude::kCrcExtra;
    case ExtendedSysState::kId: return ExtendedSysState::kCrcExtra;
    default: return std::nullopt;
  }
}

}  // namespace swarmsweep::mavlink
