// The receiver filter: sequences, agent and type filtering, counters and
// rate-limited logging.

#include "smcpc/devices/frame_receiver.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <random>
#include <stdexcept>
#include <string>

#include "frame_test_support.hpp"

namespace smcpc::devices {
namespace {

using test::Bytes;
using test::bytes;
using Clock = FrameReceiver::Clock;

static_assert(sequence_newer(1, 0));
static_assert(sequence_newer(0, 0xFFFFFFFFu));
static_assert(sequence_newer(0x7FFFFFFFu, 0));
static_assert(!sequence_newer(0x80000000u, 0));  // undefined in RFC 1982: not newer
static_assert(!sequence_newer(0, 0));
static_assert(!sequence_newer(0xFFFFFFFFu, 0));

Bytes valve(std::uint16_t agent, std::uint32_t sequence, std::int64_t step = 10) {
  ValveFrame f = test::sample_valve();
  f.header = {agent, sequence, step};
  return bytes(encode(f));
}

Bytes pose(std::uint16_t agent, std::uint32_t sequence) {
  PoseFrame f = test::sample_pose();
  f.header = {agent, sequence, 10};
  return bytes(encode(f));
}

Bytes wrench(std::uint16_t agent, std::uint32_t sequence, std::int64_t step = 10) {
  WrenchFrame f = test::sample_wrench();
  f.header = {agent, sequence, step};
  return bytes(encode(f));
}

Bytes ack(std::uint16_t agent, std::uint32_t sequence) {
  AckFrame f = test::sample_ack();
  f.header = {agent, sequence, 10};
  return bytes(encode(f));
}

FrameReceiver valve_receiver() {
  return FrameReceiver("test.receiver", {0, 1, 2, 3}, {FrameType::valve});
}

TEST(FrameReceiver, AppliesANewFrameAndAsksForAnAck) {
  FrameReceiver rx = valve_receiver();
  const Reception r = rx.accept(valve(2, 100));
  EXPECT_TRUE(r.apply());
  EXPECT_TRUE(r.ack());
  ASSERT_TRUE(r.frame.has_value());
  EXPECT_EQ(std::get<ValveFrame>(*r.frame).header.sequence, 100u);
  EXPECT_FALSE(r.reason.has_value());
  EXPECT_EQ(rx.accepted(), 1u);
  EXPECT_EQ(rx.total(), 0u);
}

TEST(FrameReceiver, DuplicateIsAckedButNotApplied) {
  FrameReceiver rx = valve_receiver();
  ASSERT_TRUE(rx.accept(valve(1, 5)).apply());
  const Reception again = rx.accept(valve(1, 5));
  EXPECT_EQ(again.disposition, Disposition::ack_only);
  EXPECT_FALSE(again.apply());
  EXPECT_TRUE(again.ack());
  ASSERT_TRUE(again.frame.has_value());
  EXPECT_EQ(frame_header(*again.frame).sequence, 5u);  // what to echo in the ack
  EXPECT_EQ(again.reason, RejectReason::duplicate);
  EXPECT_EQ(rx.count(RejectReason::duplicate), 1u);
  EXPECT_EQ(rx.accepted(), 1u);
  EXPECT_TRUE(rx.accept(valve(1, 6)).apply());
}

TEST(FrameReceiver, DuplicateAckIsDroppedNotAcked) {
  FrameReceiver rx("test.receiver", {4}, {FrameType::ack});
  const Reception first = rx.accept(ack(4, 9));
  EXPECT_TRUE(first.apply());
  EXPECT_FALSE(first.ack()) << "acks are never acked";
  const Reception again = rx.accept(ack(4, 9));
  EXPECT_EQ(again.disposition, Disposition::drop);
  EXPECT_FALSE(again.ack());
  EXPECT_EQ(again.reason, RejectReason::duplicate);
}

TEST(FrameReceiver, StaleIsDroppedAndNotAcked) {
  FrameReceiver rx = valve_receiver();
  ASSERT_TRUE(rx.accept(valve(0, 10)).apply());
  const Reception old = rx.accept(valve(0, 9));
  EXPECT_EQ(old.disposition, Disposition::drop);
  EXPECT_FALSE(old.ack());
  EXPECT_EQ(old.reason, RejectReason::stale);
  EXPECT_EQ(rx.count(RejectReason::stale), 1u);
  EXPECT_TRUE(rx.accept(valve(0, 12)).apply()) << "gaps are fine: lost frames are not stale";
  EXPECT_EQ(rx.accept(valve(0, 10)).reason, RejectReason::stale) << "no longer the newest";
}

TEST(FrameReceiver, SequenceWrapsAround) {
  FrameReceiver rx = valve_receiver();
  ASSERT_TRUE(rx.accept(valve(3, 0xFFFFFFFEu)).apply());
  EXPECT_TRUE(rx.accept(valve(3, 0xFFFFFFFFu)).apply());
  EXPECT_TRUE(rx.accept(valve(3, 0)).apply()) << "0 follows 0xFFFFFFFF";
  EXPECT_TRUE(rx.accept(valve(3, 1)).apply());
  EXPECT_EQ(rx.accept(valve(3, 0xFFFFFFFFu)).reason, RejectReason::stale);
  // Half the sequence space ahead is the one ambiguous distance: not newer.
  EXPECT_EQ(rx.accept(valve(3, 1u + 0x80000000u)).reason, RejectReason::stale);
  EXPECT_TRUE(rx.accept(valve(3, 0x80000000u)).apply());
}

TEST(FrameReceiver, SequencesAreKeptPerAgentAndType) {
  FrameReceiver rx("test.receiver", {0, 1}, {FrameType::valve, FrameType::pose});
  ASSERT_TRUE(rx.accept(valve(0, 50)).apply());
  EXPECT_TRUE(rx.accept(valve(1, 3)).apply()) << "agent 1 has its own sequence";
  EXPECT_TRUE(rx.accept(pose(0, 3)).apply()) << "pose frames have their own sequence";
  EXPECT_EQ(rx.accept(valve(0, 3)).reason, RejectReason::stale);
}

TEST(FrameReceiver, WrenchFramesAreTakenWhenListed) {
  FrameReceiver rx("test.receiver", {0, 1, 2}, {FrameType::wrench});
  const Reception r = rx.accept(wrench(2, 40, 7));
  ASSERT_TRUE(r.apply());
  EXPECT_TRUE(r.ack()) << "wrench frames are acked like valve and pose frames";
  ASSERT_TRUE(r.frame.has_value());
  const auto& w = std::get<WrenchFrame>(*r.frame);
  EXPECT_EQ(w, (WrenchFrame{{2, 40, 7}, 0.25, -0.125, 0.0375}));
  EXPECT_EQ(make_ack(w, 0).acked_type, FrameType::wrench);

  // The same sequence rules as every type: a resend is acked again, not
  // applied; an older one is stale; sequences wrap.
  const Reception again = rx.accept(wrench(2, 40, 7));
  EXPECT_EQ(again.disposition, Disposition::ack_only);
  EXPECT_TRUE(again.ack());
  EXPECT_EQ(again.reason, RejectReason::duplicate);
  EXPECT_EQ(rx.accept(wrench(2, 39)).reason, RejectReason::stale);
  EXPECT_FALSE(rx.accept(wrench(2, 39)).ack());
  ASSERT_TRUE(rx.accept(wrench(1, 0xFFFFFFFFu)).apply());
  EXPECT_TRUE(rx.accept(wrench(1, 0)).apply()) << "0 follows 0xFFFFFFFF";
  EXPECT_EQ(rx.accept(wrench(3, 1)).reason, RejectReason::unknown_agent);
  EXPECT_EQ(rx.accept(valve(0, 1)).reason, RejectReason::unexpected_type);
  EXPECT_EQ(rx.accepted(), 3u);

  rx.reset_sequences(2, FrameType::wrench);
  EXPECT_TRUE(rx.accept(wrench(2, 0)).apply()) << "a restarted sender starts again at 0";
  rx.reset_sequences();
  EXPECT_TRUE(rx.accept(wrench(1, 0)).apply());
}

TEST(FrameReceiver, WrenchFramesAreUnexpectedUnlessListed) {
  FrameReceiver rx("test.receiver", {0, 1}, {FrameType::valve, FrameType::pose, FrameType::ack});
  const Reception r = rx.accept(wrench(0, 1));
  EXPECT_EQ(r.disposition, Disposition::drop);
  EXPECT_FALSE(r.ack());
  EXPECT_EQ(r.reason, RejectReason::unexpected_type);
  EXPECT_EQ(rx.count(RejectReason::unexpected_type), 1u);
}

TEST(FrameReceiver, WrenchSequencesAreTheirOwn) {
  FrameReceiver rx("test.receiver", {0}, {FrameType::valve, FrameType::wrench});
  ASSERT_TRUE(rx.accept(valve(0, 50)).apply());
  EXPECT_TRUE(rx.accept(wrench(0, 3)).apply()) << "wrench frames have their own sequence";
  EXPECT_TRUE(rx.accept(valve(0, 51)).apply());
  EXPECT_EQ(rx.accept(wrench(0, 2)).reason, RejectReason::stale);
  rx.reset_sequences(0, FrameType::valve);
  EXPECT_EQ(rx.accept(wrench(0, 3)).reason, RejectReason::duplicate)
      << "resetting the valve sequence leaves the wrench one";
}

TEST(FrameReceiver, UnknownAgentAndUnexpectedTypeAreCounted) {
  FrameReceiver rx = valve_receiver();
  EXPECT_EQ(rx.accept(valve(4, 1)).reason, RejectReason::unknown_agent);
  EXPECT_EQ(rx.accept(valve(0xFFFF, 1)).reason, RejectReason::unknown_agent);
  EXPECT_EQ(rx.accept(pose(0, 1)).reason, RejectReason::unexpected_type);
  EXPECT_EQ(rx.accept(ack(1, 1)).reason, RejectReason::unexpected_type);
  EXPECT_EQ(rx.count(RejectReason::unknown_agent), 2u);
  EXPECT_EQ(rx.count(RejectReason::unexpected_type), 2u);
  EXPECT_EQ(rx.total(), 4u);
  EXPECT_EQ(rx.accepted(), 0u);
  EXPECT_TRUE(rx.accept(valve(0, 1)).apply()) << "a rejected frame leaves no sequence behind";
}

TEST(FrameReceiver, ParseErrorsAreCountedUnderTheParsersReason) {
  FrameReceiver rx = valve_receiver();
  Bytes d = valve(0, 1);
  d[50] ^= 1;
  EXPECT_EQ(rx.accept(d).reason, RejectReason::bad_checksum);
  d.resize(10);
  EXPECT_EQ(rx.accept(d).reason, RejectReason::too_short);
  EXPECT_EQ(rx.count(RejectReason::bad_checksum), 1u);
  EXPECT_EQ(rx.count(RejectReason::too_short), 1u);
  EXPECT_EQ(reject_reason(FrameError::out_of_range), RejectReason::out_of_range);
  EXPECT_EQ(reject_reason_name(RejectReason::bad_checksum), "bad_checksum");
  EXPECT_EQ(reject_reason_name(RejectReason::stale), "stale");
}

TEST(FrameReceiver, ResetForgetsSequencesButKeepsCounters) {
  FrameReceiver rx = valve_receiver();
  ASSERT_TRUE(rx.accept(valve(0, 1000)).apply());
  ASSERT_EQ(rx.accept(valve(0, 0)).reason, RejectReason::stale);
  rx.reset_sequences();
  EXPECT_TRUE(rx.accept(valve(0, 0)).apply()) << "a restarted sender starts again at 0";
  EXPECT_EQ(rx.count(RejectReason::stale), 1u);
}

TEST(FrameReceiver, ConstructorRejectsAnEmptyOrInvalidConfiguration) {
  EXPECT_THROW(FrameReceiver("x", {}, {FrameType::valve}), std::invalid_argument);
  EXPECT_THROW(FrameReceiver("x", {0}, {}), std::invalid_argument);
  try {
    FrameReceiver("gw.actuator", {0}, {FrameType::valve, static_cast<FrameType>(7)});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'gw.actuator'"), std::string::npos) << what;
    EXPECT_NE(what.find("frame type 7"), std::string::npos) << what;
    EXPECT_NE(what.find("given: 1, 7"), std::string::npos) << what;
    EXPECT_NE(what.find("4 (wrench)"), std::string::npos) << what;
  }
  EXPECT_THROW(FrameReceiver("x", {0}, {static_cast<FrameType>(5)}), std::invalid_argument);
  // Repeated agents are harmless.
  FrameReceiver rx("x", {2, 2, 0, 2}, {FrameType::valve});
  EXPECT_TRUE(rx.accept(valve(2, 0)).apply());
  EXPECT_TRUE(rx.accept(valve(0, 0)).apply());
}

// A stream of mostly mutated datagrams: every one is either applied or
// counted under exactly one reason, and the parser's verdict is respected.
TEST(FrameReceiver, RandomizedStreamCountsEveryRejection) {
  FrameReceiver rx("test.receiver", {0, 1, 2, 3},
                   {FrameType::valve, FrameType::ack, FrameType::wrench});
  std::mt19937_64 rng(314159);
  std::uint32_t next_sequence[8][4] = {};
  std::uint64_t applied = 0, rejected = 0, acked = 0;
  std::array<std::uint64_t, kRejectReasons> by_reason{};
  constexpr int kDatagrams = 100'000;
  for (int n = 0; n < kDatagrams; ++n) {
    const auto agent = static_cast<std::uint16_t>(rng() % 6);  // 4 and 5 unknown
    const auto kind = static_cast<unsigned>(rng() % 4);        // pose unexpected
    std::uint32_t& seq = next_sequence[agent][kind];
    // Mostly forward, sometimes a repeat or a step back.
    const unsigned roll = static_cast<unsigned>(rng() % 10);
    const std::uint32_t s = roll == 0 ? seq - 1 : roll == 1 ? seq - 5 : seq++;
    Bytes d = kind == 0   ? valve(agent, s, static_cast<std::int64_t>(rng()))
              : kind == 1 ? pose(agent, s)
              : kind == 2 ? ack(agent, s)
                          : wrench(agent, s, static_cast<std::int64_t>(rng()));
    switch (rng() % 8) {
      case 0:
      case 1:
      case 2:
        break;  // intact
      case 3:   // flip a bit
        d[rng() % d.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        break;
      case 4:  // random byte, re-signed so that it reaches the value checks
        d[rng() % d.size()] = static_cast<std::uint8_t>(rng());
        test::resign(d);
        break;
      case 5:  // truncate
        d.resize(rng() % d.size());
        break;
      case 6:  // extend
        d.resize(d.size() + 1 + rng() % 8, static_cast<std::uint8_t>(rng()));
        break;
      default:  // garbage
        d.resize(rng() % 128);
        for (auto& b : d) b = static_cast<std::uint8_t>(rng());
        break;
    }
    const ParseResult parsed = parse_frame(d);
    const Reception r = rx.accept(d);
    if (!parsed.ok()) {
      ASSERT_EQ(r.disposition, Disposition::drop);
      ASSERT_EQ(r.reason, reject_reason(parsed.error()));
    }
    if (r.apply()) {
      ASSERT_FALSE(r.reason.has_value());
      ++applied;
    } else {
      ASSERT_TRUE(r.reason.has_value());
      ++by_reason[static_cast<std::size_t>(*r.reason)];
      ++rejected;
    }
    if (r.ack()) ++acked;
  }
  EXPECT_EQ(applied + rejected, static_cast<std::uint64_t>(kDatagrams));
  EXPECT_EQ(rx.accepted(), applied);
  EXPECT_EQ(rx.total(), rejected);
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < kRejectReasons; ++i) {
    EXPECT_EQ(rx.count(static_cast<RejectReason>(i)), by_reason[i])
        << reject_reason_name(static_cast<RejectReason>(i));
    sum += rx.count(static_cast<RejectReason>(i));
  }
  EXPECT_EQ(sum, rx.total());
  // The stream is built to exercise every receiver reason and the common
  // parser ones; a generator that stopped doing so would make this test weak.
  for (RejectReason must :
       {RejectReason::unknown_agent, RejectReason::unexpected_type, RejectReason::duplicate,
        RejectReason::stale, RejectReason::bad_checksum, RejectReason::too_short,
        RejectReason::bad_length, RejectReason::bad_magic}) {
    EXPECT_GT(rx.count(must), 50u) << reject_reason_name(must);
  }
  EXPECT_GT(applied, 1000u);
  EXPECT_GT(acked, applied / 2);
}

// Logging: one line per reason per second, with the count since the last.
class FrameReceiverLogging : public ::testing::Test {
 protected:
  void SetUp() override {
    sink_ = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(1000);
    sink_->set_pattern("%l|%v");
    auto logger = std::make_shared<spdlog::logger>(kName, sink_);
    logger->set_level(spdlog::level::trace);
    spdlog::register_logger(logger);
  }
  void TearDown() override { spdlog::drop(kName); }

  std::vector<std::string> lines_containing(const std::string& needle) const {
    std::vector<std::string> out;
    for (const auto& l : sink_->last_formatted()) {
      if (l.find(needle) != std::string::npos) out.push_back(l);
    }
    return out;
  }

  static constexpr const char* kName = "test.receiver.logging";
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
};

TEST_F(FrameReceiverLogging, OneLinePerReasonPerSecondWithTheCountSinceTheLast) {
  FrameReceiver rx(kName, {0, 1}, {FrameType::valve});
  const Clock::time_point t0{};
  Bytes corrupt = valve(0, 1);
  corrupt[40] ^= 1;
  // 250 events of three reasons, one every 10 ms: 2.49 s in all.
  for (int i = 0; i < 250; ++i) {
    const auto now = t0 + std::chrono::milliseconds(10 * i);
    ASSERT_EQ(rx.accept(corrupt, now).reason, RejectReason::bad_checksum);
    ASSERT_EQ(rx.accept(valve(7, 1, -3), now).reason, RejectReason::unknown_agent);
    ASSERT_EQ(rx.accept(pose(1, 1), now).reason, RejectReason::unexpected_type);
  }
  const auto checksum = lines_containing("reason='bad_checksum'");
  ASSERT_EQ(checksum.size(), 3u);  // at 0 s, 1.0 s and 2.0 s
  EXPECT_NE(checksum[0].find("dropped 1 datagram(s)"), std::string::npos) << checksum[0];
  EXPECT_NE(checksum[1].find("dropped 100 datagram(s)"), std::string::npos) << checksum[1];
  EXPECT_NE(checksum[2].find("dropped 100 datagram(s)"), std::string::npos) << checksum[2];
  EXPECT_NE(checksum[2].find("(201 in all)"), std::string::npos) << checksum[2];
  EXPECT_NE(checksum[0].find("agent=unverified step=unverified"), std::string::npos)
      << "a header that failed its checksum is not quoted: " << checksum[0];
  EXPECT_EQ(checksum[0].rfind("warning|", 0), 0u) << checksum[0];

  const auto agent = lines_containing("reason='unknown_agent'");
  ASSERT_EQ(agent.size(), 3u);
  EXPECT_NE(agent[0].find("latest agent=7 step=-3"), std::string::npos) << agent[0];
  EXPECT_EQ(lines_containing("reason='unexpected_type'").size(), 3u);
  EXPECT_EQ(sink_->last_formatted().size(), 9u) << "one line per event type, not per datagram";

  // The last 49 of each reason have not been logged yet.
  rx.log_pending(t0 + std::chrono::milliseconds(2500));
  const auto after = lines_containing("reason='bad_checksum'");
  ASSERT_EQ(after.size(), 4u);
  EXPECT_NE(after[3].find("dropped 49 datagram(s)"), std::string::npos) << after[3];
  EXPECT_NE(after[3].find("(250 in all)"), std::string::npos) << after[3];
  EXPECT_EQ(sink_->last_formatted().size(), 12u);
  rx.log_pending(t0 + std::chrono::milliseconds(2600));
  EXPECT_EQ(sink_->last_formatted().size(), 12u) << "nothing pending, nothing written";
}

TEST_F(FrameReceiverLogging, DuplicatesAreLoggedAtInfo) {
  FrameReceiver rx(kName, {0}, {FrameType::valve});
  const Clock::time_point t0{};
  ASSERT_TRUE(rx.accept(valve(0, 1), t0).apply());
  ASSERT_EQ(rx.accept(valve(0, 1, 10), t0).reason, RejectReason::duplicate);
  const auto lines = lines_containing("reason='duplicate'");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("info|", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("agent=0 step=10"), std::string::npos) << lines[0];
}

}  // namespace
}  // namespace smcpc::devices
