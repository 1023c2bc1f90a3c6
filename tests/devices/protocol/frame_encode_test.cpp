// Encoding: exact bytes for hand-written frames, and exact round trips.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "frame_test_support.hpp"
#include "smcpc/devices/frames.hpp"

namespace smcpc::devices {
namespace {

using test::Bytes;
using test::bytes;

constexpr double kDenormMin = std::numeric_limits<double>::denorm_min();
constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kLowest = std::numeric_limits<double>::lowest();

// Parses, checks the frame compares equal, and checks it re-encodes to the
// very same bytes (which also compares the doubles bit for bit).
template <typename F>
void expect_round_trip(const F& f) {
  const auto wire = encode(f);
  const ParseResult r = parse_frame(wire);
  ASSERT_TRUE(r.ok()) << frame_error_name(r.error());
  const F* back = std::get_if<F>(&r.frame());
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(*back, f);
  EXPECT_EQ(encode(*back), wire);
  ASSERT_TRUE(r.header().has_value());
  EXPECT_EQ(*r.header(), f.header);
}

TEST(FrameEncode, SizesAreFixedPerType) {
  EXPECT_EQ(frame_size(FrameType::valve), 108u);
  EXPECT_EQ(frame_size(FrameType::pose), 64u);
  EXPECT_EQ(frame_size(FrameType::ack), 36u);
  EXPECT_EQ(frame_size(FrameType::wrench), 52u);
  EXPECT_EQ(static_cast<int>(FrameType::wrench), 4);
  EXPECT_EQ(frame_size(static_cast<FrameType>(0)), 0u);
  EXPECT_EQ(frame_size(static_cast<FrameType>(5)), 0u);
  EXPECT_EQ(encode(ValveFrame{}).size(), kValveFrameSize);
  EXPECT_EQ(encode(PoseFrame{}).size(), kPoseFrameSize);
  EXPECT_EQ(encode(AckFrame{}).size(), kAckFrameSize);
  EXPECT_EQ(encode(WrenchFrame{}).size(), kWrenchFrameSize);
  EXPECT_LE(kWrenchFrameSize, kMaxFrameSize);
  EXPECT_EQ(frame_type(Frame{WrenchFrame{}}), FrameType::wrench);
  EXPECT_EQ(frame_type(Frame{AckFrame{}}), FrameType::ack);
}

TEST(FrameEncode, ValveFrameBytesWrittenByHand) {
  ValveFrame f;
  f.header = {3, 0x01020304u, -2};
  f.period = 0.5;
  f.valve_count = 4;
  f.on_time = {0.25, 0.5, 0.0, 0.125, 0.0, 0.0, 0.0, 0.0};
  const Bytes expected = {
      0x53, 0x4D, 0x44, 0x56,                          // magic 'SMDV'
      0x01,                                            // version
      0x01,                                            // type: valve
      0x6C, 0x00,                                      // length 108
      0x03, 0x00,                                      // agent 3
      0x00, 0x00,                                      // reserved
      0x04, 0x03, 0x02, 0x01,                          // sequence 0x01020304
      0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,  // step -2
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // period 0.5
      0x00,                                            // flags
      0x04,                                            // valve_count
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00,              // reserved
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0x3F,  // on_time[0] 0.25
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // on_time[1] 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // on_time[2] 0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0, 0x3F,  // on_time[3] 0.125
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // on_time[4..7] unused
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  //
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  //
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  //
      0xDE, 0xEE, 0xFB, 0xEA,                          // CRC-32 0xEAFBEEDE (zlib)
  };
  EXPECT_EQ(bytes(encode(f)), expected);
  expect_round_trip(f);

  f.fail_safe = true;
  f.on_time = {};
  const Bytes fail_safe = bytes(encode(f));
  EXPECT_EQ(fail_safe[32], 0x01);  // flags bit 0
  EXPECT_TRUE(parse_frame(fail_safe).ok());
}

TEST(FrameEncode, PoseFrameBytesWrittenByHand) {
  PoseFrame f;
  f.header = {0x0102, 0xFFFFFFFFu, 0x0102030405060708};
  f.capture_time = 2.0;
  f.x = -1.5;
  f.y = 0.75;
  f.phi = 3.0;
  const Bytes expected = {
      0x53, 0x4D, 0x44, 0x56,                          // magic
      0x01, 0x02,                                      // version, type: pose
      0x40, 0x00,                                      // length 64
      0x02, 0x01,                                      // agent 0x0102
      0x00, 0x00,                                      // reserved
      0xFF, 0xFF, 0xFF, 0xFF,                          // sequence 0xFFFFFFFF
      0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,  // step 0x0102030405060708
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40,  // capture_time 2.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF8, 0xBF,  // x -1.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE8, 0x3F,  // y 0.75
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x08, 0x40,  // phi 3.0
      0x00, 0x00, 0x00, 0x00,                          // flags, reserved
      0x10, 0x47, 0x2C, 0xF1,                          // CRC-32 0xF12C4710
  };
  EXPECT_EQ(bytes(encode(f)), expected);
  expect_round_trip(f);
}

TEST(FrameEncode, AckFrameBytesWrittenByHand) {
  const AckFrame f{{7, 1, 5}, FrameType::valve, 0xDEADBEEFu};
  const Bytes expected = {
      0x53, 0x4D, 0x44, 0x56,                          // magic
      0x01, 0x03,                                      // version, type: ack
      0x24, 0x00,                                      // length 36
      0x07, 0x00,                                      // agent 7
      0x00, 0x00,                                      // reserved
      0x01, 0x00, 0x00, 0x00,                          // sequence 1
      0x05, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // step 5
      0x01,                                            // acked type: valve
      0x00, 0x00, 0x00,                                // reserved
      0xEF, 0xBE, 0xAD, 0xDE,                          // acked sequence 0xDEADBEEF
      0xA9, 0x3C, 0xDE, 0xB3,                          // CRC-32 0xB3DE3CA9
  };
  EXPECT_EQ(bytes(encode(f)), expected);
  expect_round_trip(f);
}

TEST(FrameEncode, WrenchFrameBytesWrittenByHand) {
  const WrenchFrame f{{5, 0x0A0B0C0Du, 7}, 1.5, -2.0, 0.25};
  const Bytes expected = {
      0x53, 0x4D, 0x44, 0x56,                          // magic
      0x01, 0x04,                                      // version, type: wrench
      0x34, 0x00,                                      // length 52
      0x05, 0x00,                                      // agent 5
      0x00, 0x00,                                      // reserved
      0x0D, 0x0C, 0x0B, 0x0A,                          // sequence 0x0A0B0C0D
      0x07, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // step 7
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF8, 0x3F,  // fx 1.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0,  // fy -2.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0x3F,  // torque 0.25
      0x1F, 0x9E, 0xC6, 0x8C,                          // CRC-32 0x8CC69E1F
  };
  EXPECT_EQ(bytes(encode(f)), expected);
  expect_round_trip(f);
}

TEST(FrameEncode, ValveRoundTripAtTheEdges) {
  ValveFrame f;
  f.header = {0xFFFF, 0xFFFFFFFFu, std::numeric_limits<std::int64_t>::min()};
  f.period = kMaxPeriod;
  f.valve_count = 8;
  f.on_time = {0.0,
               kDenormMin,
               kMaxPeriod,
               -0.0,
               1e-300,
               std::nextafter(kMaxPeriod, 0.0),
               2.2250738585072009e-308 /* largest denormal */,
               5.0};
  expect_round_trip(f);

  f.header = {0, 0, std::numeric_limits<std::int64_t>::max()};
  f.period = kDenormMin;  // the smallest positive period
  f.valve_count = 1;
  f.on_time = {kDenormMin, 0, 0, 0, 0, 0, 0, 0};
  expect_round_trip(f);
}

TEST(FrameEncode, PoseRoundTripAtTheEdges) {
  PoseFrame f;
  f.header = {0, 0xFFFFFFFFu, -1};
  f.capture_time = kLowest;
  f.x = kMax;
  f.y = -kDenormMin;
  f.phi = -0.0;
  expect_round_trip(f);

  PoseFrame occluded;
  occluded.header = {9, 0, std::numeric_limits<std::int64_t>::min()};
  occluded.capture_time = kDenormMin;
  occluded.occluded = true;
  expect_round_trip(occluded);
}

TEST(FrameEncode, WrenchRoundTripAtTheEdges) {
  expect_round_trip(WrenchFrame{{0xFFFF, 0xFFFFFFFFu, std::numeric_limits<std::int64_t>::min()},
                                kMaxWrench,
                                -kMaxWrench,
                                -0.0});
  expect_round_trip(WrenchFrame{{0, 0, std::numeric_limits<std::int64_t>::max()},
                                kDenormMin,
                                -kDenormMin,
                                std::nextafter(kMaxWrench, 0.0)});
  expect_round_trip(WrenchFrame{});  // all +0.0: an agent waiting for its first command
}

TEST(FrameEncode, AckRoundTripAndMakeAck) {
  expect_round_trip(AckFrame{{0xFFFF, 0xFFFFFFFFu, std::numeric_limits<std::int64_t>::min()},
                             FrameType::pose,
                             0xFFFFFFFFu});
  const ValveFrame v = test::sample_valve();
  const AckFrame a = make_ack(v, 77);
  EXPECT_EQ(a.header.agent, v.header.agent);
  EXPECT_EQ(a.header.step, v.header.step);
  EXPECT_EQ(a.header.sequence, 77u);
  EXPECT_EQ(a.acked_type, FrameType::valve);
  EXPECT_EQ(a.acked_sequence, v.header.sequence);
  EXPECT_EQ(make_ack(test::sample_pose(), 1).acked_type, FrameType::pose);
  expect_round_trip(a);
  const WrenchFrame w = test::sample_wrench();
  const AckFrame aw = make_ack(w, 9);
  EXPECT_EQ(aw.header, (FrameHeader{w.header.agent, 9, w.header.step}));
  EXPECT_EQ(aw.acked_type, FrameType::wrench);
  EXPECT_EQ(aw.acked_sequence, w.header.sequence);
  expect_round_trip(aw);
}

// Random valid frames of every type, values spread over many binades.
TEST(FrameEncode, RandomFramesRoundTripExactly) {
  std::mt19937_64 rng(99);
  auto u64 = [&] { return rng(); };
  auto any_finite = [&] {
    double d;
    do {
      d = std::bit_cast<double>(u64());
    } while (!std::isfinite(d));
    return d;
  };
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int n = 0; n < 5000; ++n) {
    const FrameHeader h{static_cast<std::uint16_t>(u64()), static_cast<std::uint32_t>(u64()),
                        static_cast<std::int64_t>(u64())};
    ValveFrame v;
    v.header = h;
    v.period = kMaxPeriod * (1.0 - unit(rng));  // (0, 10]
    v.valve_count = static_cast<std::uint8_t>(1 + u64() % kMaxValves);
    for (std::size_t i = 0; i < v.valve_count; ++i) v.on_time[i] = v.period * unit(rng);
    ASSERT_FALSE(check(v).has_value());
    expect_round_trip(v);

    const PoseFrame p{h, any_finite(), any_finite(), any_finite(), any_finite(), false};
    expect_round_trip(p);
    constexpr FrameType kAcked[] = {FrameType::valve, FrameType::pose, FrameType::wrench};
    expect_round_trip(AckFrame{h, kAcked[u64() % 3], static_cast<std::uint32_t>(u64())});
    // Every binade up to the limit, both signs, and the limit itself.
    auto wrench_value = [&] {
      const double x = std::ldexp(unit(rng), -static_cast<int>(u64() % 1100)) * kMaxWrench;
      return (u64() & 1) ? -x : x;
    };
    const WrenchFrame w{h, wrench_value(), wrench_value(),
                        n % 97 == 0 ? kMaxWrench : wrench_value()};
    ASSERT_FALSE(check(w).has_value());
    expect_round_trip(w);
  }
}

TEST(FrameEncode, CheckMatchesWhatTheParserWouldSay) {
  ValveFrame v = test::sample_valve();
  EXPECT_FALSE(check(v).has_value());
  v.on_time[2] = 0.3;  // longer than the period
  EXPECT_EQ(check(v), FrameError::out_of_range);
  EXPECT_EQ(parse_frame(encode(v)).error(), FrameError::out_of_range);
  v.period = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(check(v), FrameError::non_finite);  // non-finite is reported first
  EXPECT_EQ(parse_frame(encode(v)).error(), FrameError::non_finite);

  WrenchFrame w = test::sample_wrench();
  EXPECT_FALSE(check(w).has_value());
  w.torque = std::nextafter(kMaxWrench, 2e6);
  EXPECT_EQ(check(w), FrameError::out_of_range);
  EXPECT_EQ(parse_frame(encode(w)).error(), FrameError::out_of_range);
  w.fx = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(check(w), FrameError::non_finite);
  EXPECT_EQ(parse_frame(encode(w)).error(), FrameError::non_finite);
}

}  // namespace
}  // namespace smcpc::devices
