#include "smcpc/devices/frame_mac.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include "smcpc/devices/frames.hpp"

namespace smcpc::devices {

FrameMac frame_mac(const FrameKey& key, std::span<const std::uint8_t> bytes) noexcept {
  FrameMac mac{};
  unsigned int length = 0;
  // HMAC with SHA-256 and a 32-byte key cannot fail short of memory; a
  // zero MAC then verifies nothing, which is what a failure must do.
  if (HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), bytes.data(), bytes.size(),
           mac.data(), &length) == nullptr ||
      length != kMacSize) {
    mac.fill(0);
  }
  return mac;
}

std::uint16_t header_agent(std::span<const std::uint8_t> frame) noexcept {
  if (frame.size() < 10) return 0xFFFF;
  return static_cast<std::uint16_t>(frame[8] | (frame[9] << 8));
}

std::optional<std::span<const std::uint8_t>> verified_frame(
    const FrameKeys& keys, std::span<const std::uint8_t> datagram) noexcept {
  if (datagram.size() < kHeaderSize + kMacSize) return std::nullopt;
  const auto frame = datagram.first(datagram.size() - kMacSize);
  const FrameKey* key = keys.of(header_agent(frame));
  if (key == nullptr) return std::nullopt;
  const FrameMac mac = frame_mac(*key, frame);
  if (CRYPTO_memcmp(mac.data(), datagram.data() + frame.size(), kMacSize) != 0) return std::nullopt;
  return frame;
}

}  // namespace smcpc::devices
