#include "smcpc/devices/frame_link.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace smcpc::devices {
namespace {

std::vector<FrameType> receiver_types(const FrameLinkOptions& o) {
  std::vector<FrameType> types;
  for (FrameType t : o.takes) {
    if (t != FrameType::valve && t != FrameType::pose && t != FrameType::wrench) {
      throw std::invalid_argument(
          "FrameLink '" + o.name + "': takes frame type " +
          std::to_string(static_cast<unsigned>(t)) +
          "; only 1 (valve), 2 (pose) and 4 (wrench) can be taken (acks always are)");
    }
    types.push_back(t);
  }
  types.push_back(FrameType::ack);
  return types;
}

// Keyed: from the wall clock in ms (wraps every 49.7 days; RFC 1982 keeps
// it newer than an earlier life's for 24.8 days of frames at one per ms).
std::uint32_t first_sequence(const FrameLinkOptions& o) {
  if (o.keys.empty()) return 0;
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::system_clock::now().time_since_epoch());
  return static_cast<std::uint32_t>(ms.count());
}

ReliableSenderOptions sender_options(const FrameLinkOptions& o) {
  return {o.name, o.reliable, o.resend_timeout, o.max_resends, first_sequence(o)};
}

}  // namespace

FrameLink::FrameLink(UdpSocket socket, FrameLinkOptions options, FrameHandler on_frame)
    : options_(std::move(options)),
      socket_(std::move(socket)),
      receiver_(options_.name, options_.agents, receiver_types(options_)),
      sender_(sender_options(options_)),
      on_frame_(std::move(on_frame)),
      ack_sequences_(options_.agents.size(), first_sequence(options_)),
      senders_(options_.agents.size()) {
  if (options_.max_batch == 0) {
    throw std::invalid_argument("FrameLink '" + options_.name + "': max_batch must be > 0");
  }
  if (!on_frame_) on_frame_ = [](const Frame&, const Ipv4Endpoint&) {};
  if (!options_.keys.empty()) {
    for (const std::uint16_t a : options_.agents) {
      if (options_.keys.of(a) == nullptr) {
        throw std::invalid_argument("FrameLink '" + options_.name + "': no key for agent " +
                                    std::to_string(a));
      }
    }
  }
}

void FrameLink::follow_sender(std::span<const std::uint8_t> datagram, const Ipv4Endpoint& from) {
  const ParseResult parsed = parse_frame(datagram);
  if (!parsed.ok()) return;  // the receiver drops and counts it
  const FrameHeader& h = frame_header(parsed.frame());
  const FrameType type = frame_type(parsed.frame());
  const auto it = std::find(options_.agents.begin(), options_.agents.end(), h.agent);
  if (it == options_.agents.end()) return;
  auto& sender = senders_[static_cast<std::size_t>(it - options_.agents.begin())]
                         [static_cast<std::size_t>(type) - 1];
  const bool keyed = !options_.keys.empty();
  if (sender && *sender != from) {
    // Authenticated senders never restart their sequences (they start from
    // the wall clock): keeping ours is what keeps a replay out.
    if (!keyed) receiver_.reset_sequences(h.agent, type);
    ++sender_changes_;
    const auto now = Clock::now();
    if (!sender_change_line_ || now - *sender_change_line_ >= std::chrono::seconds(1)) {
      const std::uint64_t unlogged = sender_changes_ - sender_changes_logged_ - 1;
      sender_change_line_ = now;
      sender_changes_logged_ = sender_changes_;
      auto log = spdlog::get(options_.name);
      (log ? log : spdlog::default_logger())
          ->info("{}: agent {} step {}: {} frames now come from {} (was {}): sequences {}{}",
                 options_.name, h.agent, h.step,
                 type == FrameType::valve  ? "valve"
                 : type == FrameType::pose ? "pose"
                 : type == FrameType::ack  ? "ack"
                                           : "wrench",
                 to_string(from), to_string(*sender), keyed ? "kept (authenticated)" : "restart",
                 unlogged == 0
                     ? std::string()
                     : fmt::format("; {} more sender changes since the last such line", unlogged));
    }
  }
  sender = from;
}

bool FrameLink::reflected_ack(std::span<const std::uint8_t> datagram) const {
  const ParseResult parsed = parse_frame(datagram);
  if (!parsed.ok()) return false;
  const auto* ack = std::get_if<AckFrame>(&parsed.frame());
  return ack != nullptr && !sent_types_[static_cast<std::size_t>(ack->acked_type)];
}

bool FrameLink::transmit(std::span<const std::uint8_t> bytes, const Ipv4Endpoint& to) {
  if (!options_.keys.empty()) {
    // Every agent sent about has a key (checked in the constructor for the
    // served ones; the senders send only about those).
    const FrameKey* key = options_.keys.of(header_agent(bytes));
    if (key == nullptr || bytes.size() > kMaxFrameSize) return false;
    std::copy(bytes.begin(), bytes.end(), sealed_.begin());
    const FrameMac mac = frame_mac(*key, bytes);
    std::copy(mac.begin(), mac.end(), sealed_.begin() + static_cast<std::ptrdiff_t>(bytes.size()));
    bytes = std::span<const std::uint8_t>(sealed_.data(), bytes.size() + kMacSize);
  }
  if (loss_ && loss_(bytes)) {
    ++injected_losses_;
    return true;  // gone on the "wire", as far as the sender can tell
  }
  return socket_.send_to(to, bytes);
}

bool FrameLink::send(ValveFrame frame, const Ipv4Endpoint& to) {
  sent_types_[static_cast<std::size_t>(FrameType::valve)] = true;
  return transmit(sender_.prepare(frame, to, Clock::now()), to);
}

bool FrameLink::send(PoseFrame frame, const Ipv4Endpoint& to) {
  sent_types_[static_cast<std::size_t>(FrameType::pose)] = true;
  return transmit(sender_.prepare(frame, to, Clock::now()), to);
}

bool FrameLink::send(WrenchFrame frame, const Ipv4Endpoint& to) {
  sent_types_[static_cast<std::size_t>(FrameType::wrench)] = true;
  return transmit(sender_.prepare(frame, to, Clock::now()), to);
}

void FrameLink::acknowledge(const Frame& frame, const Ipv4Endpoint& to) {
  const std::uint16_t agent = frame_header(frame).agent;
  const auto it = std::find(options_.agents.begin(), options_.agents.end(), agent);
  if (it == options_.agents.end()) return;  // the receiver filter already dropped it
  std::uint32_t& sequence = ack_sequences_[static_cast<std::size_t>(it - options_.agents.begin())];
  std::optional<AckFrame> ack = std::visit(
      [&](const auto& f) -> std::optional<AckFrame> {
        if constexpr (std::is_same_v<std::decay_t<decltype(f)>, AckFrame>) {
          return std::nullopt;  // acks are never acked
        } else {
          return make_ack(f, sequence);
        }
      },
      frame);
  if (!ack) return;
  ++sequence;
  const auto bytes = encode(*ack);
  if (transmit(bytes, to)) ++acks_sent_;
}

std::size_t FrameLink::pump(std::chrono::nanoseconds wait) {
  using std::chrono::nanoseconds;
  // Room for more than the largest frame, so an oversized datagram is
  // counted as bad_length rather than cut to a plausible size.
  std::array<std::uint8_t, 2048> buffer;
  std::size_t received = 0;
  while (received < options_.max_batch) {
    nanoseconds w = nanoseconds::zero();
    if (received == 0) {
      w = std::max(wait, nanoseconds::zero());
      // Wake up in time for the next resend.
      const auto due = sender_.next_due();
      if (due != Clock::time_point::max()) {
        w = std::min(w, std::max(nanoseconds::zero(),
                                 std::chrono::duration_cast<nanoseconds>(due - Clock::now())));
      }
    }
    const auto d = socket_.receive(buffer, w);
    if (!d) break;
    ++received;
    std::span<const std::uint8_t> datagram(buffer.data(), d->size);
    if (!options_.keys.empty()) {
      const auto frame = verified_frame(options_.keys, datagram);
      if (!frame) {
        receiver_.reject(RejectReason::bad_mac);
        continue;
      }
      datagram = *frame;
      // A valid ack of a frame type this link never sent answers nothing
      // of it: its own ack reflected back, which verifies, since one key
      // serves both directions. Dropped before the receiver's sequence
      // state sees it, so that it cannot get ahead of the peer's real acks.
      // (Without keys anyone can forge an ack anyway.)
      if (reflected_ack(datagram)) {
        receiver_.reject(RejectReason::unexpected_type);
        continue;
      }
    }
    follow_sender(datagram, d->from);
    const Reception r = receiver_.accept(datagram);
    if (!r.frame) continue;  // dropped and counted by the receiver
    if (const auto* ack = std::get_if<AckFrame>(&*r.frame)) {
      if (r.apply()) sender_.on_ack(*ack);
      continue;
    }
    // Apply before acknowledging: an ack promises the frame took effect.
    if (r.apply()) on_frame_(*r.frame, d->from);
    if (options_.reliable && r.ack()) acknowledge(*r.frame, d->from);
  }
  sender_.poll(Clock::now(), [this](std::span<const std::uint8_t> bytes, const Ipv4Endpoint& to) {
    transmit(bytes, to);
  });
  return received;
}

std::size_t FrameLink::linger(std::chrono::nanoseconds quiet, std::chrono::nanoseconds bound) {
  const auto end = Clock::now() + std::max(bound, std::chrono::nanoseconds::zero());
  auto last_heard = Clock::now();
  std::size_t received = 0;
  for (auto now = Clock::now(); now < end && now - last_heard < quiet; now = Clock::now()) {
    const auto left = std::min(end - now, quiet - (now - last_heard));
    const std::uint64_t dropped = receiver_.total() - receiver_.count(RejectReason::duplicate);
    const std::size_t n = pump(std::chrono::duration_cast<std::chrono::nanoseconds>(left));
    // Only the peer is heard: a frame taken, or a duplicate (a resend whose
    // ack was lost, which is what lingering is for). A forged, garbled or
    // stale datagram must not keep an end from leaving.
    const std::uint64_t not_heard =
        receiver_.total() - receiver_.count(RejectReason::duplicate) - dropped;
    if (n > not_heard) last_heard = Clock::now();
    received += n;
  }
  return received;
}

}  // namespace smcpc::devices
