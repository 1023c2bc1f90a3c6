#pragma once
// Authenticated device frames (docs/protocol.md, "Authenticated frames"):
// with a key per agent (devices.keys), every datagram is the plain frame,
// unchanged, followed by the 32-byte HMAC-SHA256 of all of its bytes under
// the key of the agent the frame's header names. A datagram whose MAC does
// not verify is dropped and counted (bad_mac) before anything in it is
// parsed or trusted.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace smcpc::devices {

inline constexpr std::size_t kFrameKeySize = 32;  ///< [bytes] a key, as HMAC-SHA256 likes it
inline constexpr std::size_t kMacSize = 32;       ///< [bytes] the trailer
using FrameKey = std::array<std::uint8_t, kFrameKeySize>;
using FrameMac = std::array<std::uint8_t, kMacSize>;

/// The keys of a run's device links, by agent index; empty: frames are not
/// authenticated (the protocol as without keys).
struct FrameKeys {
  std::vector<FrameKey> by_agent;
  bool empty() const noexcept { return by_agent.empty(); }
  /// The key of `agent`, or null when there is none.
  const FrameKey* of(std::uint16_t agent) const noexcept {
    return agent < by_agent.size() ? &by_agent[agent] : nullptr;
  }
};

/// HMAC-SHA256(key, bytes).
FrameMac frame_mac(const FrameKey& key, std::span<const std::uint8_t> bytes) noexcept;

/// The frame inside an authenticated datagram: the bytes before the trailer,
/// when the datagram is long enough to hold a header and a trailer, the
/// agent its header names has a key, and the trailer is that key's MAC of
/// them (compared in constant time); otherwise nothing.
std::optional<std::span<const std::uint8_t>> verified_frame(
    const FrameKeys& keys, std::span<const std::uint8_t> datagram) noexcept;

/// The agent index a frame's header names (bytes 8..9, little-endian),
/// unverified; 0xFFFF when too short to have one.
std::uint16_t header_agent(std::span<const std::uint8_t> frame) noexcept;

}  // namespace smcpc::devices
