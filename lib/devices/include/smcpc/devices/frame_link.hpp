#pragma once
// One end of a device link: a UDP socket, the receiver filter in front of
// it (frame_receiver.hpp) and the resend bookkeeping behind it
// (reliable_sender.hpp). What each device process owns per socket:
//
//   actuator gateway  sends valve frames (plant.model: discrete: wrench frames)
//                     to the plant, takes acks
//   plant             takes valve (or wrench) frames (acks them), sends pose
//                     frames, takes acks
//   sensor gateway    takes pose frames (acks them)
//
// pump() is the only receiving call: it waits a bounded time for the first
// datagram, drains what is queued, passes every new valve, pose or wrench
// frame to the handler and, when reliable, acknowledges it (and a duplicate
// again) to the address it came from, settles acks, then hands out the
// resends that are due. Nothing it receives is trusted before FrameReceiver has
// checked it; everything dropped is counted there.
//
// Acks are filtered by sequence per agent like any frame, so one link takes
// acks from a single peer (each device link above has one). When frames of
// an agent and type start to come from another address (the peer restarted
// on a new port), that agent's and type's sequences restart, so the new
// sender's frames are not all taken for stale ones; logged once per change.
//
// Without keys the protocol does not authenticate: anything on the network
// that can reach the port can send well-formed frames. With keys
// (FrameLinkOptions::keys, frame_mac.hpp) every datagram out carries the
// HMAC of its agent's key and every datagram in without a valid one is
// dropped as bad_mac; sequences then start from the wall clock and are
// never forgotten on a change of address, so a captured frame replayed from
// anywhere is stale or a duplicate, never applied again (within 24.8 days of
// frames; the service layer derives a key per run), and an ack of a type
// the link never sent (its own, reflected) is dropped. Single-threaded.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "smcpc/devices/frame_mac.hpp"
#include "smcpc/devices/frame_receiver.hpp"
#include "smcpc/devices/frames.hpp"
#include "smcpc/devices/reliable_sender.hpp"
#include "smcpc/devices/udp_socket.hpp"

namespace smcpc::devices {

struct FrameLinkOptions {
  std::string name = "devices.link";  ///< spdlog logger name, e.g. "plant.link"
  std::vector<std::uint16_t> agents;  ///< agents served; frames about others are dropped
  /// Valve, pose and/or wrench: the frames handed to the handler. May be
  /// empty (a link that only sends); acks are always taken.
  std::vector<FrameType> takes;
  bool reliable = true;  ///< lockstep: ack, keep and resend; realtime: fire and forget
  std::chrono::nanoseconds resend_timeout = std::chrono::milliseconds(20);  ///< > 0
  int max_resends = 10;                                                     ///< >= 0
  std::size_t max_batch = 1024;  ///< datagrams drained per pump() at most, > 0
  /// Per agent index: authenticate every frame; empty: plain frames. Every
  /// agent this link serves or sends about needs a key.
  FrameKeys keys{};
};

/// Called for every new valve, pose or wrench frame, with the sender's address.
using FrameHandler = std::function<void(const Frame& frame, const Ipv4Endpoint& from)>;

class FrameLink {
 public:
  using Clock = std::chrono::steady_clock;

  /// Throws std::invalid_argument if agents is empty, a taken type is an
  /// ack or not a FrameType, max_batch is 0, or a ReliableSender option is
  /// out of range.
  FrameLink(UdpSocket socket, FrameLinkOptions options, FrameHandler on_frame);
  FrameLink(const FrameLink&) = delete;
  FrameLink& operator=(const FrameLink&) = delete;

  /// Numbers, encodes and transmits a new frame (kept for resending when
  /// reliable). False if the socket refused it (counted there; a reliable
  /// link retries at the next timeout).
  bool send(ValveFrame frame, const Ipv4Endpoint& to);
  bool send(PoseFrame frame, const Ipv4Endpoint& to);
  bool send(WrenchFrame frame, const Ipv4Endpoint& to);

  /// See the file comment. Returns the number of datagrams received.
  std::size_t pump(std::chrono::nanoseconds wait);

  /// Frames sent and not yet acked.
  std::size_t outstanding() const noexcept { return sender_.outstanding(); }

  /// An end's last act before it closes (TCP's TIME-WAIT, in spirit): keeps
  /// pumping, so a peer whose ack was lost gets one for its resend, until no
  /// datagram came for `quiet` or `bound` passed. Without it, the peer of an
  /// end that left at once resends its last frame into nothing and waits for
  /// an ack that never comes. Datagrams it drops (other than duplicates)
  /// do not count as heard: a flood of forged frames cannot hold it until
  /// `bound`. Returns the datagrams received meanwhile.
  std::size_t linger(std::chrono::nanoseconds quiet, std::chrono::nanoseconds bound);

  /// Whether its frames carry HMACs (FrameLinkOptions::keys).
  bool authenticated() const noexcept { return !options_.keys.empty(); }

  /// The link's resend timeout (FrameLinkOptions::resend_timeout).
  std::chrono::nanoseconds resend_timeout() const noexcept { return options_.resend_timeout; }

  /// Test hook, a lossy network: called with every datagram about to leave
  /// (new frames, resends and acks); returning true drops it unsent.
  void set_loss(std::function<bool(std::span<const std::uint8_t>)> loss) {
    loss_ = std::move(loss);
  }
  std::uint64_t injected_losses() const noexcept { return injected_losses_; }
  std::uint64_t acks_sent() const noexcept { return acks_sent_; }
  /// How often an agent's frames of one type came from another address than
  /// the last ones. Logged at most once a second (the first at once), with
  /// the count since the last line: a peer alternating its source address
  /// must not flood the log.
  std::uint64_t sender_changes() const noexcept { return sender_changes_; }

  const Ipv4Endpoint& local_endpoint() const noexcept { return socket_.local_endpoint(); }
  const UdpSocket& socket() const noexcept { return socket_; }
  const FrameReceiver& receiver() const noexcept { return receiver_; }
  FrameReceiver& receiver() noexcept { return receiver_; }
  const ReliableSender& sender() const noexcept { return sender_; }

 private:
  bool transmit(std::span<const std::uint8_t> bytes, const Ipv4Endpoint& to);
  bool reflected_ack(std::span<const std::uint8_t> datagram) const;
  void acknowledge(const Frame& frame, const Ipv4Endpoint& to);

  FrameLinkOptions options_;
  UdpSocket socket_;
  FrameReceiver receiver_;
  ReliableSender sender_;
  FrameHandler on_frame_;
  std::function<bool(std::span<const std::uint8_t>)> loss_;
  // The ack counter per served agent (parallel to options_.agents).
  std::vector<std::uint32_t> ack_sequences_;
  // Who last sent an accepted frame, per served agent and type (index type - 1).
  std::vector<std::array<std::optional<Ipv4Endpoint>, kFrameTypes>> senders_;
  void follow_sender(std::span<const std::uint8_t> datagram, const Ipv4Endpoint& from);
  std::uint64_t sender_changes_ = 0;
  std::uint64_t sender_changes_logged_ = 0;  // sender_changes_ at the last line
  std::optional<Clock::time_point> sender_change_line_;
  std::uint64_t injected_losses_ = 0;
  std::uint64_t acks_sent_ = 0;
  // The frame types this link has sent (index: FrameType value): an ack of
  // any other type is no answer to it (a reflected ack of its own).
  std::array<bool, kFrameTypes + 1> sent_types_{};
  // A keyed datagram on its way out: the frame, then its MAC.
  std::array<std::uint8_t, kMaxFrameSize + kMacSize> sealed_{};
};

}  // namespace smcpc::devices
