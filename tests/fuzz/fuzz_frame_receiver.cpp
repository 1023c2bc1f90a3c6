// FrameReceiver on an arbitrary stream of datagrams, against a model of
// what it must do. Input layout:
//
//   byte 0        configuration: bits 0..2 the frame types 1..3 taken (bit
//                 t-1 for type t), bit 4 type 4 (wrench); none of these set
//                 means all; bit 3 also serve agent 0xFFFF (agents 0..3
//                 always)
//   then chunks   [length u8][control u8][length bytes], the last one cut
//                 short by the end of the input; control bits 0..5 advance
//                 the clock by that many 100 ms, bit 6 calls log_pending(),
//                 bit 7 calls reset_sequences() before the datagram
//
// Invariants (abort on violation): the receiver never applies what
// parse_frame rejects and reports the parser's reason for it; otherwise its
// verdict (apply, duplicate, stale, unknown agent, unexpected type) is the
// model's; counters only grow, by exactly one per datagram, under the
// reason reported; ack() holds exactly for new or repeated valve, pose and
// wrench frames.

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <utility>

#include "fuzz_support.hpp"
#include "smcpc/devices/frame_receiver.hpp"

namespace smcpc::devices::fuzz {
namespace {

constexpr const char* kLogger = "fuzz.frame_receiver";

struct Snapshot {
  std::array<std::uint64_t, kRejectReasons> count{};
  std::uint64_t total = 0;
  std::uint64_t accepted = 0;
};

Snapshot snapshot(const FrameReceiver& rx) {
  Snapshot s;
  for (std::size_t i = 0; i < kRejectReasons; ++i)
    s.count[i] = rx.count(static_cast<RejectReason>(i));
  s.total = rx.total();
  s.accepted = rx.accepted();
  return s;
}

// What the receiver must do with a frame that parsed.
struct Model {
  std::vector<std::uint16_t> agents;
  std::array<bool, 5> types{};  // index = FrameType value
  std::map<std::pair<std::uint16_t, FrameType>, std::uint32_t> newest;

  std::optional<RejectReason> verdict(const Frame& f) {
    const FrameHeader& h = frame_header(f);
    const FrameType t = frame_type(f);
    if (std::find(agents.begin(), agents.end(), h.agent) == agents.end()) {
      return RejectReason::unknown_agent;
    }
    if (!types[static_cast<std::size_t>(t)]) return RejectReason::unexpected_type;
    const auto key = std::make_pair(h.agent, t);
    const auto it = newest.find(key);
    if (it != newest.end()) {
      if (h.sequence == it->second) return RejectReason::duplicate;
      // Newer means 1 .. 2^31 - 1 ahead modulo 2^32, written independently
      // of sequence_newer().
      const std::uint64_t ahead =
          (std::uint64_t{h.sequence} + (std::uint64_t{1} << 32) - it->second) %
          (std::uint64_t{1} << 32);
      if (ahead >= (std::uint64_t{1} << 31)) return RejectReason::stale;
    }
    newest[key] = h.sequence;
    return std::nullopt;
  }
};

void run(std::span<const std::uint8_t> in) {
  static const bool logger_ready = [] {
    spdlog::null_logger_mt(kLogger);  // exercise the formatting, print nothing
    return true;
  }();
  (void)logger_ready;
  if (in.empty()) return;

  Model model;
  model.agents = {0, 1, 2, 3};
  if (in[0] & 0x08) model.agents.push_back(0xFFFF);
  std::vector<FrameType> types;
  // Bit of type t in the configuration byte (bit 3 is the agent bit).
  constexpr std::uint8_t kTypeBit[] = {0, 0x01, 0x02, 0x04, 0x10};
  constexpr std::uint8_t kAllTypes = 0x17;
  for (unsigned t = 1; t <= 4; ++t) {
    if ((in[0] & kAllTypes) == 0 || (in[0] & kTypeBit[t]) != 0) {
      types.push_back(static_cast<FrameType>(t));
      model.types[t] = true;
    }
  }
  FrameReceiver rx(kLogger, model.agents, types);
  FrameReceiver::Clock::time_point now{};

  std::size_t at = 1;
  Snapshot before = snapshot(rx);
  while (at < in.size()) {
    const std::size_t length = in[at];
    const std::uint8_t control = at + 1 < in.size() ? in[at + 1] : 0;
    const std::size_t start = std::min(at + 2, in.size());
    const std::size_t n = std::min(length, in.size() - start);
    at = start + n;
    // An exact-size copy, so that AddressSanitizer sees any read past it.
    const std::vector<std::uint8_t> datagram(in.begin() + static_cast<std::ptrdiff_t>(start),
                                             in.begin() + static_cast<std::ptrdiff_t>(at));

    now += std::chrono::milliseconds(100) * (control & 0x3F);
    if (control & 0x40) rx.log_pending(now);
    if (control & 0x80) {
      rx.reset_sequences();
      model.newest.clear();
    }

    const ParseResult parsed = parse_frame(datagram);
    const Reception r = rx.accept(datagram, now);
    const Snapshot after = snapshot(rx);

    if (!parsed.ok()) {
      SMCPC_FUZZ_REQUIRE(r.disposition == Disposition::drop);
      SMCPC_FUZZ_REQUIRE(!r.frame.has_value());
      SMCPC_FUZZ_REQUIRE(r.reason == reject_reason(parsed.error()));
    } else {
      const std::optional<RejectReason> want = model.verdict(parsed.frame());
      SMCPC_FUZZ_REQUIRE(r.reason == want);
      const bool is_ack = frame_type(parsed.frame()) == FrameType::ack;
      if (!want) {
        SMCPC_FUZZ_REQUIRE(r.disposition == Disposition::apply);
      } else if (*want == RejectReason::duplicate && !is_ack) {
        SMCPC_FUZZ_REQUIRE(r.disposition == Disposition::ack_only);
      } else {
        SMCPC_FUZZ_REQUIRE(r.disposition == Disposition::drop);
      }
      if (r.frame) SMCPC_FUZZ_REQUIRE(encode_any(*r.frame) == encode_any(parsed.frame()));
      SMCPC_FUZZ_REQUIRE(r.frame.has_value() == (r.disposition != Disposition::drop));
      SMCPC_FUZZ_REQUIRE(r.ack() == (r.disposition != Disposition::drop && !is_ack));
    }

    // Counters: exactly one step, under the reason reported.
    if (r.apply()) {
      SMCPC_FUZZ_REQUIRE(after.accepted == before.accepted + 1 && after.total == before.total);
      SMCPC_FUZZ_REQUIRE(after.count == before.count);
    } else {
      SMCPC_FUZZ_REQUIRE(r.reason.has_value());
      SMCPC_FUZZ_REQUIRE(after.accepted == before.accepted && after.total == before.total + 1);
      for (std::size_t i = 0; i < kRejectReasons; ++i) {
        const bool counted = i == static_cast<std::size_t>(*r.reason);
        SMCPC_FUZZ_REQUIRE(after.count[i] == before.count[i] + (counted ? 1 : 0));
      }
    }
    before = after;
  }
}

}  // namespace
}  // namespace smcpc::devices::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  smcpc::devices::fuzz::run(std::span<const std::uint8_t>(data, size));
  return 0;
}

// Mutates the stream as bytes, then re-signs most of its chunks so that
// frames keep getting past the CRC to the receiver's own logic.
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size,
                                          unsigned int seed) {
  size = LLVMFuzzerMutate(data, size, max_size);
  std::size_t at = 1;
  unsigned bits = seed;
  while (at + 2 <= size) {
    const std::size_t n = std::min<std::size_t>(data[at], size - at - 2);
    at += 2;
    if ((bits & 3u) != 0) smcpc::devices::fuzz::resign(data + at, n);
    bits = (bits >> 2) | (bits << 30);  // a different pair of bits per chunk
    at += n;
  }
  return size;
}
