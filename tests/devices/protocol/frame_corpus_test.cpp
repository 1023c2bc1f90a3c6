// The fuzz seed corpus is written by tests/fuzz/make_corpus.py, an encoder
// of its own in Python. Each seed is named after what it must parse as, so
// this cross-checks the two encoders and the documented layout.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "frame_test_support.hpp"

namespace smcpc::devices {
namespace {

test::Bytes read(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return test::Bytes(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

const std::filesystem::path kCorpus = SMCPC_PARSE_FRAME_CORPUS;

TEST(FrameCorpus, SeedsParseAsNamed) {
  std::size_t seen = 0, valid = 0;
  for (const auto& e : std::filesystem::directory_iterator(kCorpus)) {
    const std::string name = e.path().filename().string();
    const std::string expect = name.substr(0, name.find('-'));
    const ParseResult r = parse_frame(read(e.path()));
    if (expect == "ok") {
      EXPECT_TRUE(r.ok()) << name << ": " << frame_error_name(r.error());
      ++valid;
    } else {
      ASSERT_FALSE(r.ok()) << name;
      EXPECT_EQ(frame_error_name(r.error()), expect) << name;
    }
    ++seen;
  }
  EXPECT_GE(seen, 20u) << kCorpus;
  EXPECT_GE(valid, 10u);
}

TEST(FrameCorpus, PythonAndCppEncodersAgree) {
  EXPECT_EQ(read(kCorpus / "ok-valve-basic.bin"), test::bytes(encode(test::sample_valve())));
  EXPECT_EQ(read(kCorpus / "ok-pose-basic.bin"), test::bytes(encode(test::sample_pose())));
  EXPECT_EQ(read(kCorpus / "ok-ack-valve.bin"), test::bytes(encode(test::sample_ack())));
  EXPECT_EQ(read(kCorpus / "ok-wrench-basic.bin"), test::bytes(encode(test::sample_wrench())));
  EXPECT_EQ(read(kCorpus / "ok-ack-wrench.bin"),
            test::bytes(encode(make_ack(test::sample_wrench(), 5))));
}

}  // namespace
}  // namespace smcpc::devices
