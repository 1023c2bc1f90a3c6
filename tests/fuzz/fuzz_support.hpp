#pragma once
// Shared by the fuzz targets: the libFuzzer mutation hook, and re-signing a
// mutated frame so that most mutations get past the CRC and reach the
// checks behind it (a random change passes a CRC-32 once in 2^32 tries).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "smcpc/devices/crc32.hpp"
#include "smcpc/devices/frames.hpp"

// libFuzzer's default mutator (libFuzzer provides it; replay_main.cpp
// provides a seeded stand-in for the replay build).
extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace smcpc::devices::fuzz {

/// Writes the CRC-32 of everything before the last four bytes into them.
inline void resign(std::uint8_t* data, std::size_t size) noexcept {
  if (size < kChecksumSize) return;
  const std::size_t body = size - kChecksumSize;
  const std::uint32_t crc = crc32(std::span<const std::uint8_t>(data, body));
  for (std::size_t i = 0; i < kChecksumSize; ++i) {
    data[body + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  }
}

inline std::vector<std::uint8_t> encode_any(const Frame& frame) {
  return std::visit(
      [](const auto& f) {
        const auto a = encode(f);
        return std::vector<std::uint8_t>(a.begin(), a.end());
      },
      frame);
}

/// An invariant the code under test broke: stop so the fuzzer keeps the input.
[[noreturn]] inline void violated(const char* what) noexcept {
  std::fputs("invariant violated: ", stderr);
  std::fputs(what, stderr);
  std::fputc('\n', stderr);
  std::abort();
}

#define SMCPC_FUZZ_REQUIRE(cond)                          \
  do {                                                    \
    if (!(cond)) ::smcpc::devices::fuzz::violated(#cond); \
  } while (false)

}  // namespace smcpc::devices::fuzz
