// Bytes to frames, in three phases (docs/protocol.md, "Check order"):
//   1. identify: header size, magic, version, type, and the length field and
//      the datagram size against the type's fixed size;
//   2. verify: the CRC-32 over every byte before the last four;
//   3. interpret: reserved bytes and flag bits, then the values (check()).
// Nothing is read before the size it lies in has been checked, and the
// length field is only ever compared, never used to index.

#include "smcpc/devices/crc32.hpp"
#include "smcpc/devices/frames.hpp"
#include "wire.hpp"

namespace smcpc::devices {
namespace {

using Bytes = std::span<const std::uint8_t>;

// The value checks, shared with senders.
template <typename F>
ParseResult finish(const F& f) noexcept {
  if (const auto error = check(f)) return ParseResult(*error, f.header);
  return ParseResult(Frame{f});
}

// Phase 3 for each type: `d` has exactly the type's size and a valid CRC.
ParseResult valve(Bytes d, const FrameHeader& h) noexcept {
  const std::uint8_t flags = d[wire::valve::kFlags];
  if ((flags & ~wire::valve::kFailSafe) != 0 ||
      !wire::zero(d, wire::valve::kReserved, wire::valve::kReservedSize)) {
    return ParseResult(FrameError::bad_reserved, h);
  }
  ValveFrame f;
  f.header = h;
  f.period = wire::get_f64(d, wire::valve::kPeriod);
  f.fail_safe = (flags & wire::valve::kFailSafe) != 0;
  f.valve_count = d[wire::valve::kValveCount];
  for (std::size_t i = 0; i < kMaxValves; ++i) {
    f.on_time[i] = wire::get_f64(d, wire::valve::kOnTime + 8 * i);
  }
  return finish(f);
}

ParseResult pose(Bytes d, const FrameHeader& h) noexcept {
  const std::uint8_t flags = d[wire::pose::kFlags];
  if ((flags & ~wire::pose::kOccluded) != 0 ||
      !wire::zero(d, wire::pose::kReserved, wire::pose::kReservedSize)) {
    return ParseResult(FrameError::bad_reserved, h);
  }
  PoseFrame f;
  f.header = h;
  f.capture_time = wire::get_f64(d, wire::pose::kCaptureTime);
  f.x = wire::get_f64(d, wire::pose::kX);
  f.y = wire::get_f64(d, wire::pose::kY);
  f.phi = wire::get_f64(d, wire::pose::kPhi);
  f.occluded = (flags & wire::pose::kOccluded) != 0;
  return finish(f);
}

ParseResult ack(Bytes d, const FrameHeader& h) noexcept {
  if (!wire::zero(d, wire::ack::kReserved, wire::ack::kReservedSize)) {
    return ParseResult(FrameError::bad_reserved, h);
  }
  AckFrame f;
  f.header = h;
  // Any byte is a valid value of the enum's underlying type; check() then
  // rejects what is not valve, pose or wrench.
  f.acked_type = static_cast<FrameType>(d[wire::ack::kAckedType]);
  f.acked_sequence = wire::get<std::uint32_t>(d, wire::ack::kAckedSequence);
  return finish(f);
}

// No payload reserved bytes or flags: the header's reserved field is all.
ParseResult wrench(Bytes d, const FrameHeader& h) noexcept {
  WrenchFrame f;
  f.header = h;
  f.fx = wire::get_f64(d, wire::wrench::kFx);
  f.fy = wire::get_f64(d, wire::wrench::kFy);
  f.torque = wire::get_f64(d, wire::wrench::kTorque);
  return finish(f);
}

}  // namespace

ParseResult parse_frame(std::span<const std::uint8_t> d) noexcept {
  // 1. Identify.
  if (d.size() < kHeaderSize) return FrameError::too_short;
  if (wire::get<std::uint32_t>(d, wire::kMagic) != kFrameMagic) return FrameError::bad_magic;
  if (d[wire::kVersion] != kProtocolVersion) return FrameError::bad_version;
  const auto type = static_cast<FrameType>(d[wire::kType]);
  const std::size_t size = frame_size(type);
  if (size == 0) return FrameError::bad_type;
  if (wire::get<std::uint16_t>(d, wire::kLength) != size || d.size() != size) {
    return FrameError::bad_length;
  }
  // 2. Verify. From here on d.size() == size, so every offset of the type
  // is in bounds.
  const std::size_t body = size - kChecksumSize;
  if (crc32(d.first(body)) != wire::get<std::uint32_t>(d, body)) return FrameError::bad_checksum;

  // 3. Interpret.
  const FrameHeader h{wire::get<std::uint16_t>(d, wire::kAgent),
                      wire::get<std::uint32_t>(d, wire::kSequence), wire::get_i64(d, wire::kStep)};
  if (wire::get<std::uint16_t>(d, wire::kReserved) != 0) {
    return ParseResult(FrameError::bad_reserved, h);
  }
  switch (type) {
    case FrameType::valve:
      return valve(d, h);
    case FrameType::pose:
      return pose(d, h);
    case FrameType::ack:
      return ack(d, h);
    case FrameType::wrench:
      return wrench(d, h);
  }
  return FrameError::bad_type;  // unreachable: frame_size() named the type
}

}  // namespace smcpc::devices
