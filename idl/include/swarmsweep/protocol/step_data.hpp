// One control step of the sim link, as plain C++ data: what the world senses for one agent
// (SensorBundle) and what that agent answers (Command). The world model, the in-process runner and
// the DDS lockstep all move exactly these structs; idl/swarmsweep.idl is their wire form.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace swarmsweep::protocol {

// Fixed caps shared with the IDL (plain, fixed-size DDS types allow data-sharing delivery).
// The world enforces them itself, so in-process and DDS runs see the same truncated data.
inline constexpr std::size_t kMaxEdges = 8;
inline constexpr std::size_t kMaxObstacles = 24;
inline constexpr std::size_t kMaxNeighbours = 48;
inline constexpr std::size_t kMaxInbox = 64;
inline constexpr std::size_t kMaxOutbox = 4;
inline constexpr std::size_t kRadioPayload = 48;

struct Vec3 {
  double x = 0, y = 0, z = 0;
  bool operator==(const Vec3&) const = default;
};

struct EdgeDetection {
  double distance = 0;  // signed perpendicular distance; negative = outside the arena
  double normal_x = 0;  // inward normal, body frame
  double normal_y = 0;
  bool operator==(const EdgeDetection&) const = default;
};

struct NeighbourObservation {
  std::int32_t id = 0;
  Vec3 position;    // body frame
  double yaw = 0;   // neighbour's heading relative to ours, rad
  bool operator==(const NeighbourObservation&) const = default;
};

using RadioPayload = std::vector<std::uint8_t>;

struct ReceivedMessage {
  std::int32_t sender = 0;
  bool has_position = false;
  Vec3 position;  // sender's position in the receiver's body frame, when has_position
  RadioPayload payload;
  bool operator==(const ReceivedMessage&) const = default;
};

struct Broadcast {
  double range = 0;
  RadioPayload payload;
  bool operator==(const Broadcast&) const = default;
};

struct PheromoneLevels {
  bool available = false;
  double ahead = 0, left = 0, right = 0;
  bool operator==(const PheromoneLevels&) const = default;
};

struct SensorBundle {
  std::int32_t agent_id = 0;
  std::int64_t step = 0;
  double time_s = 0;
  double period_s = 0;
  // Flight controller telemetry.
  double altitude = 0;
  Vec3 body_velocity;
  double yaw = 0;  // the autopilot's heading estimate, arbitrary reference; rad
  double yaw_rate = 0;
  std::vector<EdgeDetection> edges;
  std::vector<Vec3> obstacles;
  std::vector<NeighbourObservation> neighbours;
  std::vector<ReceivedMessage> inbox;
  bool sender_positions = false;  // does this scenario's radio report sender positions?
  PheromoneLevels pheromone;
  bool operator==(const SensorBundle&) const = default;
};

struct Command {
  std::int32_t agent_id = 0;
  std::int64_t step = 0;
  double body_vx = 0, body_vy = 0;  // m/s, body frame (x forward, y left)
  double yaw_rate = 0;              // rad/s, counter-clockwise positive
  double altitude = 0;              // m, target
  bool sampling = false;
  std::vector<Broadcast> outbox;
  std::int32_t parent = -1;  // telemetry for the monitor (controllers::Telemetry), not a setpoint
  bool operator==(const Command&) const = default;
};

}  // namespace swarmsweep::protocol
