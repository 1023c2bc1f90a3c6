// Frames to bytes. Every byte of the array is written (reserved ones as 0),
// then the CRC over all of them goes last.

#include "smcpc/devices/crc32.hpp"
#include "smcpc/devices/frames.hpp"
#include "wire.hpp"

namespace smcpc::devices {
namespace {

void put_header(std::span<std::uint8_t> out, FrameType type, const FrameHeader& h) noexcept {
  wire::put<std::uint32_t>(out, wire::kMagic, kFrameMagic);
  wire::put<std::uint8_t>(out, wire::kVersion, kProtocolVersion);
  wire::put<std::uint8_t>(out, wire::kType, static_cast<std::uint8_t>(type));
  wire::put<std::uint16_t>(out, wire::kLength, static_cast<std::uint16_t>(out.size()));
  wire::put<std::uint16_t>(out, wire::kAgent, h.agent);
  wire::put<std::uint16_t>(out, wire::kReserved, 0);
  wire::put<std::uint32_t>(out, wire::kSequence, h.sequence);
  wire::put_i64(out, wire::kStep, h.step);
}

void seal(std::span<std::uint8_t> out) noexcept {
  const std::size_t body = out.size() - kChecksumSize;
  wire::put<std::uint32_t>(out, body, crc32(out.first(body)));
}

}  // namespace

std::array<std::uint8_t, kValveFrameSize> encode(const ValveFrame& f) noexcept {
  std::array<std::uint8_t, kValveFrameSize> out{};  // reserved bytes stay 0
  put_header(out, FrameType::valve, f.header);
  wire::put_f64(out, wire::valve::kPeriod, f.period);
  wire::put<std::uint8_t>(out, wire::valve::kFlags, f.fail_safe ? wire::valve::kFailSafe : 0);
  wire::put<std::uint8_t>(out, wire::valve::kValveCount, f.valve_count);
  for (std::size_t i = 0; i < kMaxValves; ++i) {
    wire::put_f64(out, wire::valve::kOnTime + 8 * i, f.on_time[i]);
  }
  seal(out);
  return out;
}

std::array<std::uint8_t, kPoseFrameSize> encode(const PoseFrame& f) noexcept {
  std::array<std::uint8_t, kPoseFrameSize> out{};
  put_header(out, FrameType::pose, f.header);
  wire::put_f64(out, wire::pose::kCaptureTime, f.capture_time);
  wire::put_f64(out, wire::pose::kX, f.x);
  wire::put_f64(out, wire::pose::kY, f.y);
  wire::put_f64(out, wire::pose::kPhi, f.phi);
  wire::put<std::uint8_t>(out, wire::pose::kFlags, f.occluded ? wire::pose::kOccluded : 0);
  seal(out);
  return out;
}

std::array<std::uint8_t, kAckFrameSize> encode(const AckFrame& f) noexcept {
  std::array<std::uint8_t, kAckFrameSize> out{};
  put_header(out, FrameType::ack, f.header);
  wire::put<std::uint8_t>(out, wire::ack::kAckedType, static_cast<std::uint8_t>(f.acked_type));
  wire::put<std::uint32_t>(out, wire::ack::kAckedSequence, f.acked_sequence);
  seal(out);
  return out;
}

std::array<std::uint8_t, kWrenchFrameSize> encode(const WrenchFrame& f) noexcept {
  std::array<std::uint8_t, kWrenchFrameSize> out{};
  put_header(out, FrameType::wrench, f.header);
  wire::put_f64(out, wire::wrench::kFx, f.fx);
  wire::put_f64(out, wire::wrench::kFy, f.fy);
  wire::put_f64(out, wire::wrench::kTorque, f.torque);
  seal(out);
  return out;
}

}  // namespace smcpc::devices
