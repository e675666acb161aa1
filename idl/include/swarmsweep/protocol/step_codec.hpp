// The local lockstep link's wire form of one control step (lockstep.transport: local): a
// SensorBundle or Command as bytes, for a world and agents on the same machine. Native byte order
// and exact doubles, so a decoded bundle equals the encoded one bit for bit. Counts are checked
// against the same caps as the IDL's.
#pragma once

#include "swarmsweep/protocol/step_data.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace swarmsweep::protocol {

// Thrown for bytes that are not a whole, well-formed message of the expected kind.
struct MalformedStep : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Every message starts with one of these bytes.
enum class StepMessage : std::uint8_t { Hello = 1, Sensors = 2, EndOfRun = 3, Answer = 4 };

// Encoders clear `out` first (its capacity is kept: reuse one buffer per link).
void encode_hello(std::int32_t agent_id, std::vector<std::uint8_t>& out);
void encode_sensors(const SensorBundle& bundle, std::vector<std::uint8_t>& out);
void encode_end_of_run(std::vector<std::uint8_t>& out);
void encode_answer(const Command& command, std::vector<std::uint8_t>& out);

// Throws MalformedStep for an empty buffer.
StepMessage kind_of(const std::uint8_t* data, std::size_t size);
std::int32_t decode_hello(const std::uint8_t* data, std::size_t size);
// Decoders fill `into` in place (its vectors' capacity is kept).
void decode_sensors(const std::uint8_t* data, std::size_t size, SensorBundle& into);
void decode_answer(const std::uint8_t* data, std::size_t size, Command& into);

// The largest message either side can send: the receive buffer size.
std::size_t max_step_message_bytes();

}  // namespace swarmsweep::protocol
