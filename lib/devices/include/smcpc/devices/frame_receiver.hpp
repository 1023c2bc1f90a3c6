#pragma once
// The filter a gateway or the plant puts between its socket and its control
// path: parses each datagram, keeps only the agents and frame types it was
// built for, drops repeated and out-of-date sequences, and counts every drop
// per reason with rate-limited logging (at most one line per reason per
// second, with the count since the last line).
//
// Sequences are tracked per agent and frame type, with RFC 1982 serial
// number arithmetic so that the u32 counter may wrap. A repeat of the newest
// accepted sequence is a `duplicate`: in lockstep the sender resends when
// its ack was lost, so the caller acknowledges it again but must not apply
// it twice. Anything older is `stale` and is neither applied nor acked.
//
// Single-threaded: one receiver per receiving thread. Not copyable, since
// two copies would each accept the same frame once.

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smcpc/devices/frames.hpp"

namespace smcpc::devices {

/// Why a datagram was not applied: the parser's reasons (same values as
/// FrameError), then the receiver's own.
enum class RejectReason : std::uint8_t {
  too_short,
  bad_magic,
  bad_version,
  bad_type,
  bad_length,
  bad_checksum,
  bad_reserved,
  non_finite,
  out_of_range,
  unknown_agent,    ///< a valid frame about an agent this receiver does not serve
  unexpected_type,  ///< a valid frame of a type this receiver does not take
  duplicate,        ///< the sequence of the newest frame accepted for that agent and type
  stale,            ///< a sequence older than that (RFC 1982), or exactly 2^31 away
  /// On a keyed link (frame_mac.hpp): no valid HMAC. Counted by the link
  /// through reject(), before the datagram is parsed.
  bad_mac,
};
inline constexpr std::size_t kRejectReasons = 14;

constexpr RejectReason reject_reason(FrameError error) noexcept {
  return static_cast<RejectReason>(error);
}
/// The enumerator's name, e.g. "duplicate".
std::string_view reject_reason_name(RejectReason reason) noexcept;

/// RFC 1982 with SERIAL_BITS = 32: `candidate` follows `reference` if it is
/// 1 .. 2^31 - 1 ahead, modulo 2^32 (0 follows 0xFFFFFFFF). Exactly 2^31
/// ahead is undefined in the RFC; we call it not newer.
constexpr bool sequence_newer(std::uint32_t candidate, std::uint32_t reference) noexcept {
  const std::uint32_t ahead = candidate - reference;  // unsigned: wraps by definition
  return ahead != 0 && ahead < 0x8000'0000u;
}

/// What the caller does with a datagram.
enum class Disposition : std::uint8_t {
  apply,     ///< new: use the frame, and ack it if it is not an ack frame
  ack_only,  ///< a duplicate valve, pose or wrench frame: ack it again, do not use it
  drop,      ///< nothing to do (a duplicate ack frame is simply dropped)
};

struct Reception {
  Disposition disposition = Disposition::drop;
  std::optional<Frame> frame;          ///< apply and ack_only: the frame as received
  std::optional<RejectReason> reason;  ///< ack_only and drop: what was counted

  bool apply() const noexcept { return disposition == Disposition::apply; }
  /// True if the caller sends make_ack(frame) back (acks are never acked).
  bool ack() const noexcept {
    return disposition != Disposition::drop && frame.has_value() &&
           !std::holds_alternative<AckFrame>(*frame);
  }
};

class FrameReceiver {
 public:
  using Clock = std::chrono::steady_clock;

  /// `logger_name` is looked up with spdlog::get() when a line is due (the
  /// default logger if there is none by then). `agents` are the agent
  /// indices served (duplicates allowed), `types` the frame types taken
  /// (any of valve, pose, ack, wrench).
  /// Throws std::invalid_argument if either is empty or a type is not a
  /// FrameType.
  FrameReceiver(std::string logger_name, std::vector<std::uint16_t> agents,
                const std::vector<FrameType>& types);
  FrameReceiver(const FrameReceiver&) = delete;
  FrameReceiver& operator=(const FrameReceiver&) = delete;
  FrameReceiver(FrameReceiver&&) noexcept = default;
  FrameReceiver& operator=(FrameReceiver&&) noexcept = default;
  ~FrameReceiver() = default;

  /// Filters one datagram. Does not throw; allocates only when it writes a
  /// log line. `now` drives the rate limit (tests pass their own).
  Reception accept(std::span<const std::uint8_t> datagram);
  Reception accept(std::span<const std::uint8_t> datagram, Clock::time_point now);

  /// Forgets every sequence seen, so the next frame per agent and type is
  /// new whatever its sequence. For (re)activation, when a sender may have
  /// restarted from 0. Counters are kept.
  void reset_sequences() noexcept;
  /// The same for one agent and frame type (a sender that restarted);
  /// no-op for an agent not served.
  void reset_sequences(std::uint16_t agent, FrameType type) noexcept;

  /// Counts (and logs, rate-limited) a datagram the caller dropped before
  /// accept() could see it, e.g. bad_mac; nothing in it is trusted.
  void reject(RejectReason reason, Clock::time_point now = Clock::now());

  /// Writes a line now for every reason with drops not yet logged (at the
  /// end of a run, so the last second's drops are not lost).
  void log_pending(Clock::time_point now = Clock::now());

  std::uint64_t count(RejectReason reason) const noexcept;
  std::uint64_t total() const noexcept;     ///< every datagram not applied
  std::uint64_t accepted() const noexcept;  ///< every datagram applied
  const std::string& logger_name() const noexcept { return logger_; }

 private:
  struct Sequence {
    bool seen = false;
    std::uint32_t newest = 0;
  };
  struct Tally {
    std::uint64_t count = 0;
    std::uint64_t logged = 0;  // count when the last line was written
    std::optional<Clock::time_point> last_line;
    std::optional<FrameHeader> latest;  // of the newest drop, when verified
  };

  Reception drop(RejectReason reason, std::optional<FrameHeader> header, Clock::time_point now);
  void write_line(RejectReason reason, Tally& tally, Clock::time_point now);

  std::string logger_;
  std::vector<std::uint16_t> agents_;  // sorted, unique
  // Per served agent (parallel to agents_), per type (index = value - 1).
  std::vector<std::array<Sequence, kFrameTypes>> sequences_;
  std::array<bool, kFrameTypes + 1> types_{};  // index = FrameType value
  std::array<Tally, kRejectReasons> tallies_{};
  std::uint64_t accepted_ = 0;
};

}  // namespace smcpc::devices
