#pragma once
// The sending half of the lockstep resend rule (docs/protocol.md, "Sequences,
// acks and resends"), as bookkeeping without I/O:
//
// - Sequences: one u32 counter per agent and frame type, starting at 0 (or
//   first_sequence), +1
//   for every new frame; a resend carries the same number.
// - Reliable (lockstep): every frame is kept, encoded, until the receiver's
//   ack with its type and sequence arrives. A frame not acked within
//   resend_timeout of its last transmission is transmitted again; after
//   max_resends resends and one more timeout it is given up, counted as lost
//   and logged. At most one frame per agent and type is outstanding: the
//   receiver takes only the newest sequence, so a new frame for the same
//   agent and type replaces the unacknowledged one (counted as superseded).
//   Lockstep drivers wait for every ack before the next step, so that never
//   happens there.
// - Not reliable (realtime): frames are numbered and handed out once; a lost
//   frame is simply missing.
//
// The caller transmits: prepare() returns the bytes of a new frame, poll()
// hands out the resends that are due. `now` is passed in so tests can drive
// time. Single-threaded; allocates only the first time an (agent, type) pair
// is used.

#include <array>
#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "smcpc/devices/frames.hpp"
#include "smcpc/devices/udp_socket.hpp"

namespace smcpc::devices {

struct ReliableSenderOptions {
  std::string logger_name = "devices.link";  ///< spdlog logger (the default logger if absent)
  bool reliable = true;                      ///< lockstep: keep and resend until acked
  std::chrono::nanoseconds resend_timeout = std::chrono::milliseconds(20);  ///< > 0
  int max_resends = 10;  ///< resends before a frame counts as lost, >= 0
  /// Where every (agent, type) counter starts. An authenticated link starts
  /// from the wall clock in ms, so that a restarted sender's frames are
  /// newer than its previous life's and its receiver need not forget what
  /// it saw (which would let a replayed frame in).
  std::uint32_t first_sequence = 0;
};

struct SenderCounters {
  std::uint64_t sent = 0;        ///< new frames prepared
  std::uint64_t resent = 0;      ///< retransmissions handed out
  std::uint64_t acked = 0;       ///< outstanding frames whose ack arrived
  std::uint64_t lost = 0;        ///< given up after max_resends
  std::uint64_t superseded = 0;  ///< replaced while unacknowledged
  std::uint64_t unmatched_acks =
      0;  ///< acks for nothing outstanding (a late ack of a resent frame)
};

class ReliableSender {
 public:
  using Clock = std::chrono::steady_clock;

  /// Throws std::invalid_argument if resend_timeout <= 0 or max_resends < 0.
  explicit ReliableSender(ReliableSenderOptions options);

  /// Numbers the frame (writes header.sequence), encodes it and, when
  /// reliable, keeps it for resending to `to`. Returns the datagram to
  /// transmit; valid until the next call on this sender.
  std::span<const std::uint8_t> prepare(ValveFrame& frame, const Ipv4Endpoint& to,
                                        Clock::time_point now);
  std::span<const std::uint8_t> prepare(PoseFrame& frame, const Ipv4Endpoint& to,
                                        Clock::time_point now);
  std::span<const std::uint8_t> prepare(WrenchFrame& frame, const Ipv4Endpoint& to,
                                        Clock::time_point now);

  /// Settles the outstanding frame the ack names (agent, acked_type,
  /// acked_sequence). False, counted in unmatched_acks, if there is none.
  bool on_ack(const AckFrame& ack) noexcept;

  /// Calls transmit(bytes, to) for every outstanding frame whose timeout has
  /// run out, and gives up (lost) those out of resends. Returns the number
  /// of resends handed out.
  template <class Transmit>
  std::size_t poll(Clock::time_point now, Transmit&& transmit) {
    std::size_t n = 0;
    for (auto& e : entries_) {
      if (!e.outstanding || now < e.due) continue;
      if (e.resends >= options_.max_resends) {
        give_up(e);
        continue;
      }
      ++e.resends;
      ++counters_.resent;
      e.due = now + options_.resend_timeout;
      transmit(std::span<const std::uint8_t>(e.bytes.data(), e.size), e.to);
      ++n;
    }
    return n;
  }

  /// Frames sent and not yet acked (always 0 when not reliable).
  std::size_t outstanding() const noexcept;
  /// The earliest time poll() has work, or Clock::time_point::max().
  Clock::time_point next_due() const noexcept;
  const SenderCounters& counters() const noexcept { return counters_; }
  const ReliableSenderOptions& options() const noexcept { return options_; }

 private:
  struct Entry {
    std::uint16_t agent = 0;
    FrameType type = FrameType::valve;
    std::uint32_t next_sequence = 0;
    bool outstanding = false;
    std::uint32_t sequence = 0;  // of the outstanding frame
    std::int64_t step = 0;       // of the outstanding frame, for log lines
    std::array<std::uint8_t, kMaxFrameSize> bytes{};
    std::size_t size = 0;
    Ipv4Endpoint to;
    Clock::time_point due;
    int resends = 0;
  };

  Entry& entry(std::uint16_t agent, FrameType type);
  template <class F>
  std::span<const std::uint8_t> prepare_frame(F& frame, FrameType type, const Ipv4Endpoint& to,
                                              Clock::time_point now);
  void give_up(Entry& e);

  ReliableSenderOptions options_;
  std::vector<Entry> entries_;
  SenderCounters counters_;
};

}  // namespace smcpc::devices
