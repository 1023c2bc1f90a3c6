#pragma once
// Private to the protocol library: where every field sits in a datagram and
// how a little-endian value is written and read one byte at a time. The
// tables in docs/protocol.md are these offsets.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

#include "smcpc/devices/frames.hpp"

namespace smcpc::devices::wire {

// Common header (every type).
inline constexpr std::size_t kMagic = 0;      // u32
inline constexpr std::size_t kVersion = 4;    // u8
inline constexpr std::size_t kType = 5;       // u8
inline constexpr std::size_t kLength = 6;     // u16
inline constexpr std::size_t kAgent = 8;      // u16
inline constexpr std::size_t kReserved = 10;  // u16
inline constexpr std::size_t kSequence = 12;  // u32
inline constexpr std::size_t kStep = 16;      // i64
static_assert(kStep + 8 == kHeaderSize);

// Valve frame. The six reserved bytes put every f64 on an 8-byte boundary,
// so firmware that overlays a packed struct never does an unaligned double
// load (a fault on some Cortex-M cores).
namespace valve {
inline constexpr std::size_t kPeriod = 24;      // f64
inline constexpr std::size_t kFlags = 32;       // u8
inline constexpr std::size_t kValveCount = 33;  // u8
inline constexpr std::size_t kReserved = 34;    // 6 x u8
inline constexpr std::size_t kReservedSize = 6;
inline constexpr std::size_t kOnTime = 40;  // 8 x f64
inline constexpr std::size_t kChecksum = kOnTime + 8 * kMaxValves;
inline constexpr std::uint8_t kFailSafe = 0x01;  // flags bit 0
static_assert(kChecksum + kChecksumSize == kValveFrameSize);
}  // namespace valve

namespace pose {
inline constexpr std::size_t kCaptureTime = 24;  // f64
inline constexpr std::size_t kX = 32;            // f64
inline constexpr std::size_t kY = 40;            // f64
inline constexpr std::size_t kPhi = 48;          // f64
inline constexpr std::size_t kFlags = 56;        // u8
inline constexpr std::size_t kReserved = 57;     // 3 x u8
inline constexpr std::size_t kReservedSize = 3;
inline constexpr std::size_t kChecksum = 60;
inline constexpr std::uint8_t kOccluded = 0x01;  // flags bit 0
static_assert(kChecksum + kChecksumSize == kPoseFrameSize);
}  // namespace pose

namespace ack {
inline constexpr std::size_t kAckedType = 24;  // u8
inline constexpr std::size_t kReserved = 25;   // 3 x u8
inline constexpr std::size_t kReservedSize = 3;
inline constexpr std::size_t kAckedSequence = 28;  // u32
inline constexpr std::size_t kChecksum = 32;
static_assert(kChecksum + kChecksumSize == kAckFrameSize);
}  // namespace ack

// Wrench frame: three f64 on 8-byte boundaries, no reserved bytes.
namespace wrench {
inline constexpr std::size_t kFx = 24;      // f64
inline constexpr std::size_t kFy = 32;      // f64
inline constexpr std::size_t kTorque = 40;  // f64
inline constexpr std::size_t kChecksum = 48;
static_assert(kChecksum + kChecksumSize == kWrenchFrameSize);
}  // namespace wrench

// Unsigned integers, least significant byte first. Callers have checked the
// span's size against the fixed frame size before they read or write, so
// the offsets above are always in bounds.
template <typename U>
void put(std::span<std::uint8_t> out, std::size_t at, U value) noexcept {
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    out[at + i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
}

template <typename U>
U get(std::span<const std::uint8_t> in, std::size_t at) noexcept {
  U value = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    value = static_cast<U>(value | static_cast<U>(static_cast<U>(in[at + i]) << (8 * i)));
  }
  return value;
}

// Two's complement and IEEE 754 binary64 go through their bit patterns, so
// -0.0, denormals and NaN payloads survive exactly.
inline void put_i64(std::span<std::uint8_t> out, std::size_t at, std::int64_t v) noexcept {
  put<std::uint64_t>(out, at, static_cast<std::uint64_t>(v));
}
inline std::int64_t get_i64(std::span<const std::uint8_t> in, std::size_t at) noexcept {
  return static_cast<std::int64_t>(get<std::uint64_t>(in, at));
}
inline void put_f64(std::span<std::uint8_t> out, std::size_t at, double v) noexcept {
  put<std::uint64_t>(out, at, std::bit_cast<std::uint64_t>(v));
}
inline double get_f64(std::span<const std::uint8_t> in, std::size_t at) noexcept {
  return std::bit_cast<double>(get<std::uint64_t>(in, at));
}

/// True if every byte of [at, at + n) is zero.
inline bool zero(std::span<const std::uint8_t> in, std::size_t at, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    if (in[at + i] != 0) return false;
  }
  return true;
}

/// +0.0 exactly: "must be 0" fields admit one encoding, not -0.0 as well.
inline bool positive_zero(double v) noexcept {
  return std::bit_cast<std::uint64_t>(v) == 0;
}

}  // namespace smcpc::devices::wire
