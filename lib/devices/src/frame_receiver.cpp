#include "smcpc/devices/frame_receiver.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace smcpc::devices {
namespace {

static_assert(static_cast<std::size_t>(RejectReason::out_of_range) + 1 == kFrameErrors,
              "RejectReason starts with the FrameError values, in the same order");
static_assert(static_cast<std::size_t>(RejectReason::bad_mac) + 1 == kRejectReasons);

constexpr auto kLogInterval = std::chrono::seconds(1);

std::size_t index(RejectReason r) noexcept {
  return static_cast<std::size_t>(r);
}

std::size_t index(FrameType t) noexcept {
  return static_cast<std::size_t>(t);
}

std::string describe_types(const std::vector<FrameType>& types) {
  std::string s;
  for (FrameType t : types) {
    if (!s.empty()) s += ", ";
    s += std::to_string(static_cast<unsigned>(t));
  }
  return s;
}

}  // namespace

std::string_view reject_reason_name(RejectReason reason) noexcept {
  if (index(reason) < kFrameErrors) return frame_error_name(static_cast<FrameError>(reason));
  switch (reason) {
    case RejectReason::unknown_agent:
      return "unknown_agent";
    case RejectReason::unexpected_type:
      return "unexpected_type";
    case RejectReason::duplicate:
      return "duplicate";
    case RejectReason::stale:
      return "stale";
    case RejectReason::bad_mac:
      return "bad_mac";
    default:
      return "unknown";
  }
}

FrameReceiver::FrameReceiver(std::string logger_name, std::vector<std::uint16_t> agents,
                             const std::vector<FrameType>& types)
    : logger_(std::move(logger_name)), agents_(std::move(agents)) {
  if (agents_.empty()) {
    throw std::invalid_argument("FrameReceiver '" + logger_ + "': no agents to accept");
  }
  if (types.empty()) {
    throw std::invalid_argument("FrameReceiver '" + logger_ + "': no frame types to accept");
  }
  for (FrameType t : types) {
    if (frame_size(t) == 0) {
      throw std::invalid_argument(
          "FrameReceiver '" + logger_ + "': frame type " +
          std::to_string(static_cast<unsigned>(t)) +
          " is not one of 1 (valve), 2 (pose), 3 (ack), 4 (wrench); given: " +
          describe_types(types));
    }
    types_[index(t)] = true;
  }
  std::sort(agents_.begin(), agents_.end());
  agents_.erase(std::unique(agents_.begin(), agents_.end()), agents_.end());
  sequences_.resize(agents_.size());
}

Reception FrameReceiver::accept(std::span<const std::uint8_t> datagram) {
  return accept(datagram, Clock::now());
}

Reception FrameReceiver::accept(std::span<const std::uint8_t> datagram, Clock::time_point now) {
  const ParseResult parsed = parse_frame(datagram);
  if (!parsed) return drop(reject_reason(parsed.error()), parsed.header(), now);

  const Frame& frame = parsed.frame();
  const FrameHeader& h = frame_header(frame);
  const FrameType type = frame_type(frame);
  const auto agent = std::lower_bound(agents_.begin(), agents_.end(), h.agent);
  if (agent == agents_.end() || *agent != h.agent) return drop(RejectReason::unknown_agent, h, now);
  if (!types_[index(type)]) return drop(RejectReason::unexpected_type, h, now);

  Sequence& seq = sequences_[static_cast<std::size_t>(agent - agents_.begin())][index(type) - 1];
  if (seq.seen && !sequence_newer(h.sequence, seq.newest)) {
    if (h.sequence != seq.newest) return drop(RejectReason::stale, h, now);
    Reception r = drop(RejectReason::duplicate, h, now);
    // The sender is resending because our ack was lost: it needs another.
    if (type != FrameType::ack) {
      r.disposition = Disposition::ack_only;
      r.frame = frame;
    }
    return r;
  }
  seq = Sequence{true, h.sequence};
  ++accepted_;
  return Reception{Disposition::apply, frame, std::nullopt};
}

void FrameReceiver::reset_sequences() noexcept {
  std::fill(sequences_.begin(), sequences_.end(), std::array<Sequence, kFrameTypes>{});
}

void FrameReceiver::reset_sequences(std::uint16_t agent, FrameType type) noexcept {
  const auto t = index(type);
  if (t < 1 || t > kFrameTypes) return;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    if (agents_[i] == agent) sequences_[i][t - 1] = Sequence{};
  }
}

Reception FrameReceiver::drop(RejectReason reason, std::optional<FrameHeader> header,
                              Clock::time_point now) {
  Tally& t = tallies_[index(reason)];
  ++t.count;
  t.latest = header;
  // Rate limit: the first drop of a reason is logged at once, later ones
  // only once a second has passed since that reason's last line.
  if (!t.last_line || now - *t.last_line >= kLogInterval) write_line(reason, t, now);
  return Reception{Disposition::drop, std::nullopt, reason};
}

void FrameReceiver::reject(RejectReason reason, Clock::time_point now) {
  drop(reason, std::nullopt, now);
}

void FrameReceiver::write_line(RejectReason reason, Tally& t, Clock::time_point now) {
  const std::uint64_t since = t.count - t.logged;
  t.logged = t.count;
  t.last_line = now;
  auto log = spdlog::get(logger_);
  if (!log) log = spdlog::default_logger();
  // A resend after a lost ack is the protocol working; everything else
  // means a sender or the network misbehaves.
  const auto level = reason == RejectReason::duplicate ? spdlog::level::info : spdlog::level::warn;
  // Agent and step are quoted only when the checksum vouched for them.
  if (t.latest) {
    log->log(level, "dropped {} datagram(s) reason='{}' latest agent={} step={} ({} in all)", since,
             reject_reason_name(reason), t.latest->agent, t.latest->step, t.count);
  } else {
    log->log(level,
             "dropped {} datagram(s) reason='{}' latest agent=unverified step=unverified ({} in "
             "all)",
             since, reject_reason_name(reason), t.count);
  }
}

void FrameReceiver::log_pending(Clock::time_point now) {
  for (std::size_t i = 0; i < kRejectReasons; ++i) {
    Tally& t = tallies_[i];
    if (t.count != t.logged) write_line(static_cast<RejectReason>(i), t, now);
  }
}

std::uint64_t FrameReceiver::count(RejectReason reason) const noexcept {
  const std::size_t i = index(reason);
  return i < kRejectReasons ? tallies_[i].count : 0;
}

std::uint64_t FrameReceiver::total() const noexcept {
  std::uint64_t n = 0;
  for (const Tally& t : tallies_) n += t.count;
  return n;
}

std::uint64_t FrameReceiver::accepted() const noexcept {
  return accepted_;
}

}  // namespace smcpc::devices
