// parse_frame on arbitrary bytes. Invariants (abort on violation):
//  - whatever parses re-encodes to exactly the input (decode/encode is a
//    bijection), has the type's fixed size and passes check();
//  - an error is a FrameError, with a header exactly when the checksum held;
//  - identification does not depend on the CRC bytes: a bad_checksum input
//    re-signed gets past the checksum.

#include "fuzz_support.hpp"

namespace smcpc::devices::fuzz {
namespace {

bool after_checksum(FrameError e) {
  return e == FrameError::bad_reserved || e == FrameError::non_finite ||
         e == FrameError::out_of_range;
}

void check_one(std::span<const std::uint8_t> in, bool may_resign) {
  const ParseResult r = parse_frame(in);
  if (r.ok()) {
    const Frame& f = r.frame();
    const std::vector<std::uint8_t> again = encode_any(f);
    SMCPC_FUZZ_REQUIRE(again.size() == in.size());
    SMCPC_FUZZ_REQUIRE(in.size() == frame_size(frame_type(f)));
    SMCPC_FUZZ_REQUIRE(std::memcmp(again.data(), in.data(), in.size()) == 0);
    SMCPC_FUZZ_REQUIRE(!std::visit([](const auto& x) { return check(x).has_value(); }, f));
    SMCPC_FUZZ_REQUIRE(r.header().has_value() && *r.header() == frame_header(f));
    return;
  }
  const FrameError e = r.error();
  SMCPC_FUZZ_REQUIRE(static_cast<std::size_t>(e) < kFrameErrors);
  SMCPC_FUZZ_REQUIRE(r.header().has_value() == after_checksum(e));
  if (e == FrameError::bad_checksum && may_resign) {
    std::vector<std::uint8_t> fixed(in.begin(), in.end());
    resign(fixed.data(), fixed.size());
    const ParseResult again = parse_frame(fixed);
    SMCPC_FUZZ_REQUIRE(again.ok() || after_checksum(again.error()));
    check_one(fixed, false);
  }
}

}  // namespace
}  // namespace smcpc::devices::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  smcpc::devices::fuzz::check_one(std::span<const std::uint8_t>(data, size), true);
  return 0;
}

// Three mutations in four get a correct CRC, so that they reach the checks
// behind it; the fourth keeps exercising the checksum itself.
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size,
                                          unsigned int seed) {
  size = LLVMFuzzerMutate(data, size, max_size);
  if (seed % 4 != 0) smcpc::devices::fuzz::resign(data, size);
  return size;
}
