#include "smcpc/devices/reliable_sender.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace smcpc::devices {
namespace {

const char* type_name(FrameType t) {
  switch (t) {
    case FrameType::valve:
      return "valve";
    case FrameType::pose:
      return "pose";
    case FrameType::ack:
      return "ack";
    case FrameType::wrench:
      return "wrench";
  }
  return "unknown";
}

std::shared_ptr<spdlog::logger> logger(const std::string& name) {
  auto log = spdlog::get(name);
  return log ? log : spdlog::default_logger();
}

}  // namespace

ReliableSender::ReliableSender(ReliableSenderOptions options) : options_(std::move(options)) {
  if (options_.resend_timeout <= std::chrono::nanoseconds::zero()) {
    throw std::invalid_argument("ReliableSender '" + options_.logger_name + "': resend_timeout " +
                                std::to_string(options_.resend_timeout.count()) +
                                " [ns] must be > 0");
  }
  if (options_.max_resends < 0) {
    throw std::invalid_argument("ReliableSender '" + options_.logger_name + "': max_resends " +
                                std::to_string(options_.max_resends) + " must be >= 0");
  }
}

ReliableSender::Entry& ReliableSender::entry(std::uint16_t agent, FrameType type) {
  for (auto& e : entries_) {
    if (e.agent == agent && e.type == type) return e;
  }
  Entry e;
  e.agent = agent;
  e.type = type;
  e.next_sequence = options_.first_sequence;
  entries_.push_back(e);
  return entries_.back();
}

template <class F>
std::span<const std::uint8_t> ReliableSender::prepare_frame(F& frame, FrameType type,
                                                            const Ipv4Endpoint& to,
                                                            Clock::time_point now) {
  Entry& e = entry(frame.header.agent, type);
  if (e.outstanding) {
    ++counters_.superseded;
    logger(options_.logger_name)
        ->debug("superseded unacknowledged {} frame agent={} step={} seq={} by step={}",
                type_name(type), e.agent, e.step, e.sequence, frame.header.step);
  }
  frame.header.sequence = e.next_sequence++;
  const auto bytes = encode(frame);
  std::copy(bytes.begin(), bytes.end(), e.bytes.begin());
  e.size = bytes.size();
  e.sequence = frame.header.sequence;
  e.step = frame.header.step;
  e.to = to;
  e.resends = 0;
  e.due = now + options_.resend_timeout;
  e.outstanding = options_.reliable;
  ++counters_.sent;
  return {e.bytes.data(), e.size};
}

std::span<const std::uint8_t> ReliableSender::prepare(ValveFrame& frame, const Ipv4Endpoint& to,
                                                      Clock::time_point now) {
  return prepare_frame(frame, FrameType::valve, to, now);
}

std::span<const std::uint8_t> ReliableSender::prepare(PoseFrame& frame, const Ipv4Endpoint& to,
                                                      Clock::time_point now) {
  return prepare_frame(frame, FrameType::pose, to, now);
}

std::span<const std::uint8_t> ReliableSender::prepare(WrenchFrame& frame, const Ipv4Endpoint& to,
                                                      Clock::time_point now) {
  return prepare_frame(frame, FrameType::wrench, to, now);
}

bool ReliableSender::on_ack(const AckFrame& ack) noexcept {
  for (auto& e : entries_) {
    if (e.outstanding && e.agent == ack.header.agent && e.type == ack.acked_type &&
        e.sequence == ack.acked_sequence) {
      e.outstanding = false;
      ++counters_.acked;
      return true;
    }
  }
  ++counters_.unmatched_acks;
  return false;
}

void ReliableSender::give_up(Entry& e) {
  e.outstanding = false;
  ++counters_.lost;
  logger(options_.logger_name)
      ->warn("lost {} frame agent={} step={} seq={} to {}: no ack after {} resend(s)",
             type_name(e.type), e.agent, e.step, e.sequence, to_string(e.to), e.resends);
}

std::size_t ReliableSender::outstanding() const noexcept {
  return static_cast<std::size_t>(std::count_if(entries_.begin(), entries_.end(),
                                                [](const Entry& e) { return e.outstanding; }));
}

ReliableSender::Clock::time_point ReliableSender::next_due() const noexcept {
  auto t = Clock::time_point::max();
  for (const auto& e : entries_) {
    if (e.outstanding) t = std::min(t, e.due);
  }
  return t;
}

}  // namespace smcpc::devices
