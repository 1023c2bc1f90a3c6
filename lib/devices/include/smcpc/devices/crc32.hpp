#pragma once
// CRC-32 as in IEEE 802.3, zlib and PNG: reflected, polynomial 0xEDB88320,
// initial value and final xor 0xFFFFFFFF. It guards every device datagram
// (docs/protocol.md). At our frame lengths (under 1000 bits) it detects every
// error of up to four flipped bits (Hamming distance 5 up to 2974 data bits,
// Koopman, DSN 2002) and every burst of up to 32 bits.

#include <cstdint>
#include <span>

namespace smcpc::devices {

/// CRC-32 of `bytes`; crc32("123456789") == 0xCBF43926. Table driven,
/// no allocation, never throws.
std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept;

/// Continues a CRC over more bytes: crc32_update(crc32(a), b) == crc32(a + b),
/// and crc32_update(0, a) == crc32(a).
std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> bytes) noexcept;

}  // namespace smcpc::devices
