// Parsing: every rejection reason from a specific mutation, the documented
// check order, and exhaustive bit flips and truncations.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "frame_test_support.hpp"
#include "smcpc/devices/frames.hpp"

namespace smcpc::devices {
namespace {

using test::Bytes;
using test::bytes;
using test::resign;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

FrameError error_of(const Bytes& d) {
  const ParseResult r = parse_frame(d);
  EXPECT_FALSE(r.ok());
  return r.ok() ? FrameError::out_of_range : r.error();
}

std::vector<Bytes> samples() {
  return {bytes(encode(test::sample_valve())), bytes(encode(test::sample_pose())),
          bytes(encode(test::sample_ack())), bytes(encode(test::sample_wrench())),
          bytes(encode(make_ack(test::sample_wrench(), 3)))};
}

TEST(FrameReject, SamplesAreValid) {
  for (const Bytes& d : samples()) EXPECT_TRUE(parse_frame(d).ok());
}

TEST(FrameReject, TooShort) {
  EXPECT_EQ(error_of({}), FrameError::too_short);
  Bytes d = bytes(encode(test::sample_ack()));
  d.resize(kHeaderSize - 1);
  EXPECT_EQ(error_of(d), FrameError::too_short);
  d[0] = 0;  // too short wins over a bad magic: nothing is read before the size
  EXPECT_EQ(error_of(d), FrameError::too_short);
}

TEST(FrameReject, BadMagic) {
  for (std::size_t i = 0; i < 4; ++i) {
    Bytes d = bytes(encode(test::sample_pose()));
    d[i] ^= 0x20;  // 'S' -> 's' and so on
    resign(d);
    EXPECT_EQ(error_of(d), FrameError::bad_magic) << i;
  }
}

TEST(FrameReject, BadVersion) {
  for (std::uint8_t v : {0, 2, 255}) {
    Bytes d = bytes(encode(test::sample_valve()));
    d[test::kOffVersion] = v;
    resign(d);
    EXPECT_EQ(error_of(d), FrameError::bad_version) << int{v};
  }
}

TEST(FrameReject, BadType) {
  for (std::uint8_t t : {0, 5, 0x81, 0x84, 255}) {
    Bytes d = bytes(encode(test::sample_valve()));
    d[test::kOffType] = t;
    resign(d);
    EXPECT_EQ(error_of(d), FrameError::bad_type) << int{t};
  }
}

TEST(FrameReject, BadLength) {
  // The length field disagrees with the type (datagram size right).
  Bytes d = bytes(encode(test::sample_valve()));
  test::put_u16(d, test::kOffLength, 107);
  resign(d);
  EXPECT_EQ(error_of(d), FrameError::bad_length);
  test::put_u16(d, test::kOffLength, 0xFFFF);
  resign(d);
  EXPECT_EQ(error_of(d), FrameError::bad_length);

  // The datagram is longer than the type, length field as the type says.
  d = bytes(encode(test::sample_ack()));
  d.push_back(0);
  resign(d);
  EXPECT_EQ(error_of(d), FrameError::bad_length);

  // Length field and datagram agree with each other, not with the type.
  d = bytes(encode(test::sample_valve()));
  d[test::kOffType] = static_cast<std::uint8_t>(FrameType::pose);
  resign(d);
  EXPECT_EQ(error_of(d), FrameError::bad_length);
  d[test::kOffType] = static_cast<std::uint8_t>(FrameType::wrench);
  resign(d);
  EXPECT_EQ(error_of(d), FrameError::bad_length);
  d = bytes(encode(test::sample_wrench()));
  d[test::kOffType] = static_cast<std::uint8_t>(FrameType::ack);
  resign(d);
  EXPECT_EQ(error_of(d), FrameError::bad_length);
}

TEST(FrameReject, BadChecksum) {
  for (Bytes d : samples()) {
    d[kHeaderSize] ^= 0x01;
    EXPECT_EQ(error_of(d), FrameError::bad_checksum);
    EXPECT_FALSE(parse_frame(d).header().has_value()) << "an unverified header is not quoted";
    d[kHeaderSize] ^= 0x01;
    d.back() ^= 0x80;  // the CRC field itself
    EXPECT_EQ(error_of(d), FrameError::bad_checksum);
  }
}

TEST(FrameReject, BadReserved) {
  auto expect_reserved = [](Bytes d, std::size_t at, std::uint8_t value) {
    d.at(at) = value;
    resign(d);
    const ParseResult r = parse_frame(d);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error(), FrameError::bad_reserved) << "offset " << at;
    EXPECT_TRUE(r.header().has_value()) << "the checksum held, so the header is known";
  };
  const Bytes valve = bytes(encode(test::sample_valve()));
  const Bytes pose = bytes(encode(test::sample_pose()));
  const Bytes ack = bytes(encode(test::sample_ack()));
  const Bytes wrench = bytes(encode(test::sample_wrench()));
  // The wrench frame has no payload reserved bytes or flags: only the header's.
  for (const Bytes& d : {valve, pose, ack, wrench}) {
    expect_reserved(d, test::kOffReserved, 1);
    expect_reserved(d, test::kOffReserved + 1, 0x80);
  }
  for (std::size_t i = 0; i < 6; ++i) expect_reserved(valve, test::kOffValveReserved + i, 1);
  for (std::uint8_t bit = 1; bit != 0; bit = static_cast<std::uint8_t>(bit << 1)) {
    if (bit == 1) continue;  // bit 0 is defined (fail-safe, occluded)
    expect_reserved(valve, test::kOffValveFlags, bit);
    expect_reserved(pose, test::kOffPoseFlags, bit);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    expect_reserved(pose, test::kOffPoseReserved + i, 0x10);
    expect_reserved(ack, test::kOffAckReserved + i, 0x10);
  }
}

// Every floating-point field, set to every kind of non-finite value, with a
// correct checksum.
TEST(FrameReject, NonFiniteWithCorrectChecksum) {
  const double bad[] = {kNaN, -kNaN, std::numeric_limits<double>::signaling_NaN(),
                        kInf, -kInf, std::bit_cast<double>(std::uint64_t{0x7FF0000000000001})};
  std::vector<std::pair<Bytes, std::size_t>> fields;
  const Bytes valve = bytes(encode(test::sample_valve()));
  fields.emplace_back(valve, test::kOffValvePeriod);
  for (std::size_t i = 0; i < kMaxValves; ++i)
    fields.emplace_back(valve, test::kOffValveOnTime + 8 * i);
  const Bytes pose = bytes(encode(test::sample_pose()));
  for (std::size_t at : {test::kOffPoseTime, test::kOffPoseX, test::kOffPoseY, test::kOffPosePhi}) {
    fields.emplace_back(pose, at);
  }
  const Bytes wrench = bytes(encode(test::sample_wrench()));
  for (std::size_t at : {test::kOffWrenchFx, test::kOffWrenchFy, test::kOffWrenchTorque}) {
    fields.emplace_back(wrench, at);
  }
  for (const auto& [base, at] : fields) {
    for (double v : bad) {
      Bytes d = base;
      test::put_f64(d, at, v);
      resign(d);
      EXPECT_EQ(error_of(d), FrameError::non_finite) << "offset " << at;
    }
  }
  // Unused slots and the pose of an occluded body are checked for
  // finiteness too, before their "must be 0" rule.
  ValveFrame v = test::sample_valve();
  v.valve_count = 1;
  v.on_time = {0.1, 0, 0, 0, 0, 0, 0, kInf};
  EXPECT_EQ(error_of(bytes(encode(v))), FrameError::non_finite);
}

TEST(FrameReject, OutOfRangeValve) {
  auto error_with = [](auto change) {
    ValveFrame f = test::sample_valve();
    change(f);
    return error_of(bytes(encode(f)));
  };
  EXPECT_EQ(error_with([](ValveFrame& f) { f.period = 0.0; }), FrameError::out_of_range);
  EXPECT_EQ(error_with([](ValveFrame& f) { f.period = -0.2; }), FrameError::out_of_range);
  EXPECT_EQ(error_with([](ValveFrame& f) { f.period = std::nextafter(kMaxPeriod, 11.0); }),
            FrameError::out_of_range);
  EXPECT_EQ(error_with([](ValveFrame& f) { f.valve_count = 0; }), FrameError::out_of_range);
  EXPECT_EQ(error_with([](ValveFrame& f) { f.valve_count = 9; }), FrameError::out_of_range);
  EXPECT_EQ(error_with([](ValveFrame& f) { f.on_time[7] = std::nextafter(f.period, 1.0); }),
            FrameError::out_of_range);
  EXPECT_EQ(error_with([](ValveFrame& f) { f.on_time[0] = -1e-9; }), FrameError::out_of_range);
  // Slots beyond valve_count: +0.0 only (the sample's on_time[6] is 0.15).
  EXPECT_EQ(error_with([](ValveFrame& f) { f.valve_count = 6; }), FrameError::out_of_range);
  EXPECT_EQ(error_with([](ValveFrame& f) {
              f.valve_count = 7;
              f.on_time[7] = -0.0;
            }),
            FrameError::out_of_range);
  // Fail-safe closes every valve: no on-time may say otherwise.
  EXPECT_EQ(error_with([](ValveFrame& f) { f.fail_safe = true; }), FrameError::out_of_range);
  ValveFrame ok = test::sample_valve();
  ok.valve_count = 7;
  ok.on_time[7] = 0.0;
  EXPECT_TRUE(parse_frame(encode(ok)).ok());
}

TEST(FrameReject, OutOfRangePoseAndAck) {
  PoseFrame p = test::sample_pose();
  p.occluded = true;  // but x, y, phi still set
  EXPECT_EQ(error_of(bytes(encode(p))), FrameError::out_of_range);
  p.x = p.y = p.phi = 0.0;
  EXPECT_TRUE(parse_frame(encode(p)).ok());
  p.phi = -0.0;
  EXPECT_EQ(error_of(bytes(encode(p))), FrameError::out_of_range);

  for (std::uint8_t t : {0, 3, 5, 255}) {
    Bytes d = bytes(encode(test::sample_ack()));
    d[test::kOffAckType] = t;
    resign(d);
    const ParseResult r = parse_frame(d);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error(), FrameError::out_of_range) << int{t};
    ASSERT_TRUE(r.header().has_value());
    EXPECT_EQ(*r.header(), test::sample_ack().header);
  }
}

TEST(FrameReject, OutOfRangeWrench) {
  // |fx|, |fy|, |torque| <= kMaxWrench = 1e6 (docs/protocol.md): the limit
  // itself is in range, the next double beyond it is not, either sign.
  EXPECT_EQ(kMaxWrench, 1e6);
  const double over = std::nextafter(kMaxWrench, 2e6);
  for (std::size_t field = 0; field < 3; ++field) {
    for (double v : {over, -over, 1e300, -std::numeric_limits<double>::max()}) {
      WrenchFrame f = test::sample_wrench();
      (field == 0 ? f.fx : field == 1 ? f.fy : f.torque) = v;
      const ParseResult r = parse_frame(encode(f));
      ASSERT_FALSE(r.ok()) << field << " " << v;
      EXPECT_EQ(r.error(), FrameError::out_of_range) << field << " " << v;
      ASSERT_TRUE(r.header().has_value());
      EXPECT_EQ(*r.header(), f.header);
    }
    for (double v : {kMaxWrench, -kMaxWrench, -0.0, 0.0}) {
      WrenchFrame f = test::sample_wrench();
      (field == 0 ? f.fx : field == 1 ? f.fy : f.torque) = v;
      EXPECT_TRUE(parse_frame(encode(f)).ok()) << field << " " << v;
    }
  }
  // Non-finite is reported before out of range.
  WrenchFrame f = test::sample_wrench();
  f.fx = 2e6;
  f.torque = kNaN;
  EXPECT_EQ(error_of(bytes(encode(f))), FrameError::non_finite);
}

TEST(FrameReject, AckOfAWrenchFrameIsValid) {
  Bytes d = bytes(encode(test::sample_ack()));
  d[test::kOffAckType] = static_cast<std::uint8_t>(FrameType::wrench);
  resign(d);
  const ParseResult r = parse_frame(d);
  ASSERT_TRUE(r.ok()) << frame_error_name(r.error());
  EXPECT_EQ(std::get<AckFrame>(r.frame()).acked_type, FrameType::wrench);
}

TEST(FrameReject, CheckOrder) {
  // The checksum is verified before anything behind it is interpreted.
  Bytes d = bytes(encode(test::sample_valve()));
  d[test::kOffReserved] = 1;
  EXPECT_EQ(error_of(d), FrameError::bad_checksum);
  // Reserved before values.
  ValveFrame v = test::sample_valve();
  v.period = kNaN;
  d = bytes(encode(v));
  d[test::kOffValveReserved] = 1;
  resign(d);
  EXPECT_EQ(error_of(d), FrameError::bad_reserved);
  // Non-finite before out of range.
  v.valve_count = 0;
  EXPECT_EQ(error_of(bytes(encode(v))), FrameError::non_finite);
  // Identification before the checksum: magic, version, type, length.
  d = bytes(encode(test::sample_valve()));
  d[0] = 0;
  d[test::kOffVersion] = 9;
  EXPECT_EQ(error_of(d), FrameError::bad_magic);
  d[0] = 0x53;
  d[test::kOffType] = 9;
  EXPECT_EQ(error_of(d), FrameError::bad_version);
  d[test::kOffVersion] = 1;
  EXPECT_EQ(error_of(d), FrameError::bad_type);
  d[test::kOffType] = 1;
  d.pop_back();
  EXPECT_EQ(error_of(d), FrameError::bad_length);
}

// What a single flipped bit at offset `at` must be reported as.
FrameError expected_for_bit_flip(std::size_t at) {
  if (at < 4) return FrameError::bad_magic;
  if (at == test::kOffVersion) return FrameError::bad_version;
  if (at == test::kOffType) return FrameError::bad_type;  // or bad_length, see below
  if (at == test::kOffLength || at == test::kOffLength + 1) return FrameError::bad_length;
  return FrameError::bad_checksum;
}

TEST(FrameReject, EverySingleBitFlipIsRejected) {
  for (const Bytes& good : samples()) {
    for (std::size_t at = 0; at < good.size(); ++at) {
      for (int bit = 0; bit < 8; ++bit) {
        Bytes d = good;
        d[at] = static_cast<std::uint8_t>(d[at] ^ (1u << bit));
        const ParseResult r = parse_frame(d);
        ASSERT_FALSE(r.ok()) << "size " << good.size() << " byte " << at << " bit " << bit;
        FrameError want = expected_for_bit_flip(at);
        // A type flipped into another valid type no longer fits the size.
        if (at == test::kOffType && frame_size(static_cast<FrameType>(d[at])) != 0) {
          want = FrameError::bad_length;
        }
        EXPECT_EQ(r.error(), want) << "size " << good.size() << " byte " << at << " bit " << bit;
      }
    }
  }
}

// CRC-32 has Hamming distance 5 at these lengths, so two flipped bits are
// caught as well; this checks the whole pipeline, not just the polynomial.
TEST(FrameReject, EveryDoubleBitFlipIsRejected) {
  for (const Bytes& good :
       {bytes(encode(test::sample_pose())), bytes(encode(test::sample_wrench()))}) {
    const std::size_t bits = good.size() * 8;
    std::size_t tried = 0;
    for (std::size_t a = 0; a < bits; ++a) {
      for (std::size_t b = a + 1; b < bits; ++b) {
        Bytes d = good;
        d[a / 8] = static_cast<std::uint8_t>(d[a / 8] ^ (1u << (a % 8)));
        d[b / 8] = static_cast<std::uint8_t>(d[b / 8] ^ (1u << (b % 8)));
        ASSERT_FALSE(parse_frame(d).ok())
            << "size " << good.size() << " bits " << a << " and " << b;
        ++tried;
      }
    }
    EXPECT_EQ(tried, bits * (bits - 1) / 2);
  }
}

TEST(FrameReject, EveryTruncationAndExtensionIsRejected) {
  for (const Bytes& good : samples()) {
    for (std::size_t n = 0; n < good.size(); ++n) {
      const Bytes d(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
      const FrameError want = n < kHeaderSize ? FrameError::too_short : FrameError::bad_length;
      EXPECT_EQ(error_of(d), want) << "truncated to " << n << " of " << good.size();
    }
    for (std::size_t extra = 1; extra <= 16; ++extra) {
      Bytes d = good;
      d.resize(good.size() + extra, 0);
      resign(d);  // even with a checksum that matches the longer datagram
      EXPECT_EQ(error_of(d), FrameError::bad_length) << "extended by " << extra;
    }
  }
}

// The parser must not look past the span it is given: parse a frame from
// the front of a larger buffer whose tail would make it valid.
TEST(FrameReject, ReadsOnlyTheGivenSpan) {
  const Bytes good = bytes(encode(test::sample_valve()));
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_FALSE(parse_frame(std::span<const std::uint8_t>(good.data(), n)).ok()) << n;
  }
  EXPECT_TRUE(parse_frame(std::span<const std::uint8_t>(good.data(), good.size())).ok());
}

TEST(FrameReject, ErrorNames) {
  EXPECT_EQ(frame_error_name(FrameError::too_short), "too_short");
  EXPECT_EQ(frame_error_name(FrameError::bad_checksum), "bad_checksum");
  EXPECT_EQ(frame_error_name(FrameError::out_of_range), "out_of_range");
  EXPECT_EQ(frame_error_name(static_cast<FrameError>(200)), "unknown");
}

}  // namespace
}  // namespace smcpc::devices
