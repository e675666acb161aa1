// libFuzzer target for the MAVLink parser: any byte stream, fed in two pieces, must neither crash
// nor yield a frame that does not re-encode to a frame the parser takes back unchanged.
#include "swarmsweep/mavlink/frame.hpp"

#include <cstdint>
#include <cstdlib>

using namespace swarmsweep::mavlink;

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}

void exercise(const Frame& f) {
  // Unpacking must cope with any payload length.
  (void)as<Heartbeat>(f), (void)as<CommandAck>(f), (void)as<DistanceSensor>(f), (void)as<SetPositionTargetLocalNed>(f);
  Frame copy = f;
  copy.signature.reset();
  copy.incompat_flags = 0;
  const auto extra = frame_crc_extra(f.msgid);  // also a dialect message the codec does not decode
  check(extra.has_value());
  const auto bytes = serialize(copy, *extra);
  Parser again;
  int frames = 0;
  again.feed(bytes, [&](const Frame& g) {
    ++frames;
    check(g.msgid == f.msgid && g.payload == f.payload && g.seq == f.seq && g.sysid == f.sysid);
  });
  check(frames == 1);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::size_t half = size / 2;
  Parser plain;
  plain.feed({data, half}, exercise);
  plain.feed({data + half, size - half}, exercise);
  Parser strict(Verifier(key_from_text("fuzz"), false));
  strict.feed({data, size}, [](const Frame& f) { check(f.signature.has_value()); });
  return 0;
}
