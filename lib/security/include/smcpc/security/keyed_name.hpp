#pragma once
// Opaque names: a secure run's DDS topics and partitions are named by a
// keyed digest of their plain names, because the permissions documents that
// name them are sent in clear during the authentication handshake.

#include <cstddef>
#include <string>
#include <string_view>

namespace smcpc::security {

/// `hex_digits` (at most 64) lowercase hex digits of HMAC-SHA256(key, text).
std::string keyed_digest_hex(std::string_view key, std::string_view text, std::size_t hex_digits);

/// `bytes` bytes from OpenSSL's random generator, as lowercase hex.
/// Throws std::runtime_error when the generator fails.
std::string random_hex(std::size_t bytes);

}  // namespace smcpc::security
