#include "smcpc/devices/crc32.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

namespace smcpc::devices {
namespace {

std::span<const std::uint8_t> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// The definition, one bit at a time, with no table: what the table-driven
// implementation must agree with.
std::uint32_t reference_crc32(std::span<const std::uint8_t> bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::uint8_t b : bytes) {
    c ^= b;
    for (int i = 0; i < 8; ++i) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

TEST(Crc32, KnownAnswers) {
  EXPECT_EQ(crc32(as_bytes("123456789")), 0xCBF43926u);  // the catalogue check value
  EXPECT_EQ(crc32(as_bytes("")), 0x00000000u);
  EXPECT_EQ(crc32(as_bytes("a")), 0xE8B7BE43u);
  EXPECT_EQ(crc32(as_bytes("The quick brown fox jumps over the lazy dog")), 0x414FA339u);
  const std::vector<std::uint8_t> zeros(32, 0x00), ones(32, 0xFF);
  EXPECT_EQ(crc32(zeros), 0x190A55ADu);  // values from Python's zlib.crc32
  EXPECT_EQ(crc32(ones), 0xFF6CAB0Bu);
}

TEST(Crc32, ReferenceItselfIsRight) {
  EXPECT_EQ(reference_crc32(as_bytes("123456789")), 0xCBF43926u);
}

TEST(Crc32, MatchesBitwiseReferenceOnRandomBuffers) {
  std::mt19937 rng(20240607);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::size_t> length(0, 300);
  for (int n = 0; n < 3000; ++n) {
    std::vector<std::uint8_t> buf(length(rng));
    for (auto& b : buf) b = static_cast<std::uint8_t>(byte(rng));
    ASSERT_EQ(crc32(buf), reference_crc32(buf))
        << "buffer " << n << " of " << buf.size() << " bytes";
  }
}

TEST(Crc32, UpdateContinuesAtEverySplit) {
  std::mt19937 rng(7);
  std::vector<std::uint8_t> buf(200);
  for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
  const std::uint32_t whole = crc32(buf);
  const std::span<const std::uint8_t> all(buf);
  for (std::size_t split = 0; split <= buf.size(); ++split) {
    ASSERT_EQ(crc32_update(crc32(all.first(split)), all.subspan(split)), whole) << split;
  }
}

}  // namespace
}  // namespace smcpc::devices
