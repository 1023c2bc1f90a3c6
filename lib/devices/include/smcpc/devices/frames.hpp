#pragma once
// The device datagram formats; docs/protocol.md is the byte-level reference.
//
//   valve frame   actuator gateway -> valve board (or the plant standing in)
//   pose frame    motion-capture relay (or the plant) -> sensor gateway
//   ack frame     receiver -> sender, so that lockstep can resend a lost one
//   wrench frame  ideal actuator gateway -> plant (plant.model: discrete)
//
// Each type has one fixed size. Fields are little-endian and written byte by
// byte, so neither the host's byte order nor struct padding reaches the wire.
// Encoding and parsing are a bijection: whatever parses re-encodes to exactly
// the datagram it came from, because everything without a meaning (reserved
// bytes, undefined flag bits, unused on-time slots, the pose of an occluded
// body) must be zero.
//
// Nothing here allocates, throws, logs or keeps state; frame_receiver.hpp
// adds the per-sender state (duplicates, staleness) and the drop counters.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <variant>

namespace smcpc::devices {

/// The first four bytes of every datagram: 'S' 'M' 'D' 'V' (0x53 0x4D 0x44
/// 0x56), i.e. 0x56444D53 read as a little-endian u32.
inline constexpr std::uint32_t kFrameMagic = 0x56444D53u;
inline constexpr std::uint8_t kProtocolVersion = 1;

enum class FrameType : std::uint8_t { valve = 1, pose = 2, ack = 3, wrench = 4 };
inline constexpr std::size_t kFrameTypes = 4;  ///< FrameType values are 1 .. kFrameTypes

inline constexpr std::size_t kHeaderSize = 24;       ///< [bytes] common to all types
inline constexpr std::size_t kChecksumSize = 4;      ///< [bytes] CRC-32, last in every frame
inline constexpr std::size_t kValveFrameSize = 108;  ///< [bytes] whole datagram
inline constexpr std::size_t kPoseFrameSize = 64;    ///< [bytes] whole datagram
inline constexpr std::size_t kAckFrameSize = 36;     ///< [bytes] whole datagram
inline constexpr std::size_t kWrenchFrameSize = 52;  ///< [bytes] whole datagram
inline constexpr std::size_t kMaxFrameSize = kValveFrameSize;

/// The fixed datagram size of a type [bytes]; 0 for a value that names no type.
constexpr std::size_t frame_size(FrameType type) noexcept {
  switch (type) {
    case FrameType::valve:
      return kValveFrameSize;
    case FrameType::pose:
      return kPoseFrameSize;
    case FrameType::ack:
      return kAckFrameSize;
    case FrameType::wrench:
      return kWrenchFrameSize;
  }
  return 0;
}

inline constexpr std::size_t kMaxValves = 8;  ///< on-time slots in a valve frame
inline constexpr double kMaxPeriod = 10.0;    ///< [s] longest valve period T accepted
/// [N], [N m] largest |fx|, |fy|, |torque| of a wrench frame: far beyond any
/// ABS, a guard against values that would overflow the model.
inline constexpr double kMaxWrench = 1e6;

/// The header fields that carry information (magic, version, type, length
/// and the reserved field are implied by the frame's C++ type).
struct FrameHeader {
  std::uint16_t agent = 0;     ///< the agent index the frame is about
  std::uint32_t sequence = 0;  ///< per sender, agent and type: +1 per new frame, wraps
  std::int64_t step = 0;       ///< [steps] the control step the frame belongs to
  friend bool operator==(const FrameHeader&, const FrameHeader&) = default;
};

/// Actuator gateway -> board: open valve i for on_time[i] at the start of
/// the period.
struct ValveFrame {
  FrameHeader header;
  double period = 0.0;                       ///< T [s], 0 < T <= kMaxPeriod
  bool fail_safe = false;                    ///< all valves closed; then every on_time is 0
  std::uint8_t valve_count = 0;              ///< valves on the board, 1 .. kMaxValves
  std::array<double, kMaxValves> on_time{};  ///< [s] 0 <= on_time[i] <= T for i < valve_count,
                                             ///< +0.0 beyond
  friend bool operator==(const ValveFrame&, const ValveFrame&) = default;
};

/// Motion-capture relay -> sensor gateway: the measured pose (inertial
/// frame). No velocities: the cameras measure pose only, and estimating
/// rates belongs to the controller, which knows T and its filter.
struct PoseFrame {
  FrameHeader header;
  double capture_time = 0.0;  ///< [s] since the run's epoch, when the cameras saw the body
  double x = 0.0;             ///< [m] inertial frame
  double y = 0.0;             ///< [m] inertial frame
  double phi = 0.0;           ///< [rad] heading, inertial frame
  bool occluded = false;      ///< body not seen: x, y and phi are +0.0 and mean nothing
  friend bool operator==(const PoseFrame&, const PoseFrame&) = default;
};

/// Receiver -> sender: "I have your frame". The header's agent and step echo
/// the acked frame's; its sequence is the acker's own (per agent, for acks).
struct AckFrame {
  FrameHeader header;
  FrameType acked_type = FrameType::valve;  ///< valve, pose or wrench (acks are not acked)
  std::uint32_t acked_sequence = 0;         ///< the acked frame's header sequence
  friend bool operator==(const AckFrame&, const AckFrame&) = default;
};

/// Ideal actuator gateway -> plant: the ideal actuator's board. The
/// inertial-frame force and torque applied during step header.step, what
/// the exact discrete model (plant.model: discrete) realises exactly.
struct WrenchFrame {
  FrameHeader header;
  double fx = 0.0;      ///< [N] inertial frame, |fx| <= kMaxWrench
  double fy = 0.0;      ///< [N] inertial frame, |fy| <= kMaxWrench
  double torque = 0.0;  ///< [N m] about z, |torque| <= kMaxWrench
  friend bool operator==(const WrenchFrame&, const WrenchFrame&) = default;
};

/// One alternative per type; new types are appended, so indices stay.
using Frame = std::variant<ValveFrame, PoseFrame, AckFrame, WrenchFrame>;

FrameType frame_type(const Frame& frame) noexcept;
const FrameHeader& frame_header(const Frame& frame) noexcept;

/// Why a datagram is not a frame, in the order parse_frame checks: first
/// what identifies the datagram (bytes 0..7 and its size), then the
/// checksum, and only then anything inside. See docs/protocol.md.
enum class FrameError : std::uint8_t {
  too_short,     ///< fewer than kHeaderSize bytes
  bad_magic,     ///< bytes 0..3 are not 'S' 'M' 'D' 'V'
  bad_version,   ///< not kProtocolVersion
  bad_type,      ///< not a FrameType
  bad_length,    ///< length field or datagram size differs from the type's fixed size
  bad_checksum,  ///< CRC-32 over the preceding bytes differs from the last four
  bad_reserved,  ///< a reserved byte or an undefined flag bit is not zero
  non_finite,    ///< a NaN or an infinity in a floating-point field
  out_of_range,  ///< a value outside the range the type documents
};
inline constexpr std::size_t kFrameErrors = 9;
/// The enumerator's name, e.g. "bad_checksum".
std::string_view frame_error_name(FrameError error) noexcept;

/// The value checks parse_frame applies after the checksum: non_finite for
/// any floating-point field first, then out_of_range. A sender calls them
/// before it encodes; encode() itself writes whatever it is given.
std::optional<FrameError> check(const ValveFrame& frame) noexcept;
std::optional<FrameError> check(const PoseFrame& frame) noexcept;
std::optional<FrameError> check(const AckFrame& frame) noexcept;
std::optional<FrameError> check(const WrenchFrame& frame) noexcept;

std::array<std::uint8_t, kValveFrameSize> encode(const ValveFrame& frame) noexcept;
std::array<std::uint8_t, kPoseFrameSize> encode(const PoseFrame& frame) noexcept;
std::array<std::uint8_t, kAckFrameSize> encode(const AckFrame& frame) noexcept;
std::array<std::uint8_t, kWrenchFrameSize> encode(const WrenchFrame& frame) noexcept;

/// The ack for `acked`; `sequence` is the acker's own counter.
AckFrame make_ack(const ValveFrame& acked, std::uint32_t sequence) noexcept;
AckFrame make_ack(const PoseFrame& acked, std::uint32_t sequence) noexcept;
AckFrame make_ack(const WrenchFrame& acked, std::uint32_t sequence) noexcept;

/// Either a frame or the first error found.
class ParseResult {
 public:
  // Implicit, so that the parser can return a frame or an error alike.
  ParseResult(const Frame& frame) noexcept : value_(frame) {}
  ParseResult(FrameError error, std::optional<FrameHeader> header = std::nullopt) noexcept
      : value_(error), header_(header) {}

  bool ok() const noexcept { return value_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }
  /// Precondition ok() (std::bad_variant_access otherwise).
  const Frame& frame() const { return std::get<Frame>(value_); }
  /// Precondition !ok() (std::bad_variant_access otherwise).
  FrameError error() const { return std::get<FrameError>(value_); }
  /// The header, whenever the checksum held: for every frame, and for
  /// bad_reserved, non_finite and out_of_range. Fields of a datagram that
  /// failed earlier are not worth quoting, so there is none then.
  std::optional<FrameHeader> header() const noexcept;

 private:
  std::variant<Frame, FrameError> value_;
  std::optional<FrameHeader> header_;  // errors only
};

/// Decodes one datagram. Reads only within `datagram`, never trusts the
/// length field for memory access, never allocates or throws.
ParseResult parse_frame(std::span<const std::uint8_t> datagram) noexcept;

}  // namespace smcpc::devices
