#pragma once
// Sample frames and byte surgery for the protocol tests. Offsets here are
// written out by hand from docs/protocol.md, not taken from the library, so
// a mistake in either shows up as a disagreement.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "smcpc/devices/crc32.hpp"
#include "smcpc/devices/frames.hpp"

namespace smcpc::devices::test {

using Bytes = std::vector<std::uint8_t>;

inline ValveFrame sample_valve() {
  ValveFrame f;
  f.header = {3, 41, 1200};
  f.period = 0.2;
  f.valve_count = 8;
  f.on_time = {0.0, 0.05, 0.2, 0.1, 0.0, 0.001, 0.15, 0.0};
  return f;
}

inline PoseFrame sample_pose() {
  PoseFrame f;
  f.header = {2, 7, 99};
  f.capture_time = 19.8;
  f.x = 1.25;
  f.y = -0.5;
  f.phi = 3.0;
  return f;
}

inline AckFrame sample_ack() {
  return make_ack(sample_valve(), 5);
}

inline WrenchFrame sample_wrench() {
  WrenchFrame f;
  f.header = {1, 12, 300};
  f.fx = 0.25;
  f.fy = -0.125;
  f.torque = 0.0375;
  return f;
}

template <std::size_t N>
Bytes bytes(const std::array<std::uint8_t, N>& a) {
  return Bytes(a.begin(), a.end());
}

inline Bytes bytes(const Frame& f) {
  return std::visit([](const auto& x) { return bytes(encode(x)); }, f);
}

inline void put_u16(Bytes& d, std::size_t at, std::uint16_t v) {
  d.at(at) = static_cast<std::uint8_t>(v);
  d.at(at + 1) = static_cast<std::uint8_t>(v >> 8);
}

inline void put_u32(Bytes& d, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) d.at(at + i) = static_cast<std::uint8_t>(v >> (8 * i));
}

inline void put_f64(Bytes& d, std::size_t at, double v) {
  const auto u = std::bit_cast<std::uint64_t>(v);
  for (std::size_t i = 0; i < 8; ++i) d.at(at + i) = static_cast<std::uint8_t>(u >> (8 * i));
}

/// Recomputes the CRC in the last four bytes, so that a mutation reaches
/// the checks behind the checksum.
inline void resign(Bytes& d) {
  if (d.size() < 4) return;
  const std::size_t body = d.size() - 4;
  put_u32(d, body, crc32(std::span<const std::uint8_t>(d.data(), body)));
}

// Hand-written offsets (docs/protocol.md).
inline constexpr std::size_t kOffVersion = 4;
inline constexpr std::size_t kOffType = 5;
inline constexpr std::size_t kOffLength = 6;
inline constexpr std::size_t kOffReserved = 10;
inline constexpr std::size_t kOffValvePeriod = 24;
inline constexpr std::size_t kOffValveFlags = 32;
inline constexpr std::size_t kOffValveCount = 33;
inline constexpr std::size_t kOffValveReserved = 34;  // 6 bytes
inline constexpr std::size_t kOffValveOnTime = 40;    // 8 x f64
inline constexpr std::size_t kOffPoseTime = 24;
inline constexpr std::size_t kOffPoseX = 32;
inline constexpr std::size_t kOffPoseY = 40;
inline constexpr std::size_t kOffPosePhi = 48;
inline constexpr std::size_t kOffPoseFlags = 56;
inline constexpr std::size_t kOffPoseReserved = 57;  // 3 bytes
inline constexpr std::size_t kOffAckType = 24;
inline constexpr std::size_t kOffAckReserved = 25;  // 3 bytes
inline constexpr std::size_t kOffAckSequence = 28;
inline constexpr std::size_t kOffWrenchFx = 24;
inline constexpr std::size_t kOffWrenchFy = 32;
inline constexpr std::size_t kOffWrenchTorque = 40;

}  // namespace smcpc::devices::test
