// Acks and resends (docs/protocol.md, "Sequences, acks and resends"): the
// sender's bookkeeping on a fake clock, then two links on 127.0.0.1 with a
// lossy "wire" (FrameLink::set_loss) dropping frames and acks on purpose.

#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "smcpc/devices/frame_link.hpp"
#include "smcpc/devices/reliable_sender.hpp"

namespace smcpc::devices {
namespace {

using namespace std::chrono_literals;
using Clock = ReliableSender::Clock;

ValveFrame valve(std::uint16_t agent, std::int64_t step) {
  ValveFrame f;
  f.header.agent = agent;
  f.header.step = step;
  f.period = 0.2;
  f.valve_count = 6;
  f.on_time[1] = 0.05;
  return f;
}

TEST(ReliableSender, NumbersFramesPerAgentAndType) {
  ReliableSender s({"test", false, 10ms, 3});
  const Ipv4Endpoint to{0x7F000001u, 9};
  const auto now = Clock::now();
  for (std::uint32_t n = 0; n < 3; ++n) {
    ValveFrame f = valve(0, n);
    s.prepare(f, to, now);
    EXPECT_EQ(f.header.sequence, n);
  }
  ValveFrame other = valve(1, 0);
  s.prepare(other, to, now);
  EXPECT_EQ(other.header.sequence, 0u);
  PoseFrame p;
  s.prepare(p, to, now);
  EXPECT_EQ(p.header.sequence, 0u);
  EXPECT_EQ(s.outstanding(), 0u) << "not reliable: nothing is kept";
}

TEST(ReliableSender, ResendsUntilAckedThenGivesUpAfterMaxResends) {
  ReliableSender s({"test", true, 10ms, 2});
  const Ipv4Endpoint to{0x7F000001u, 9};
  const auto t0 = Clock::now();
  ValveFrame f = valve(3, 7);
  const auto first = s.prepare(f, to, t0);
  const std::vector<std::uint8_t> bytes(first.begin(), first.end());
  EXPECT_EQ(s.outstanding(), 1u);
  EXPECT_EQ(s.next_due(), t0 + 10ms);

  std::vector<std::vector<std::uint8_t>> resent;
  auto keep = [&](std::span<const std::uint8_t> b, const Ipv4Endpoint& e) {
    EXPECT_EQ(e, to);
    resent.emplace_back(b.begin(), b.end());
  };
  EXPECT_EQ(s.poll(t0 + 9ms, keep), 0u) << "not due yet";
  EXPECT_EQ(s.poll(t0 + 10ms, keep), 1u);
  EXPECT_EQ(s.poll(t0 + 15ms, keep), 0u) << "the timer restarts at each resend";
  EXPECT_EQ(s.poll(t0 + 20ms, keep), 1u);
  ASSERT_EQ(resent.size(), 2u);
  EXPECT_EQ(resent[0], bytes) << "a resend is the same datagram, same sequence";
  EXPECT_EQ(s.poll(t0 + 30ms, keep), 0u);  // out of resends: lost
  EXPECT_EQ(s.outstanding(), 0u);
  EXPECT_EQ(s.counters().lost, 1u);
  EXPECT_EQ(s.counters().resent, 2u);

  // An ack settles the outstanding frame; a second ack matches nothing.
  ValveFrame g = valve(3, 8);
  s.prepare(g, to, t0);
  const AckFrame ack = make_ack(g, 0);
  EXPECT_TRUE(s.on_ack(ack));
  EXPECT_FALSE(s.on_ack(ack));
  EXPECT_EQ(s.counters().acked, 1u);
  EXPECT_EQ(s.counters().unmatched_acks, 1u);
  EXPECT_EQ(s.outstanding(), 0u);

  // A new frame for the same agent and type replaces an unacked one.
  ValveFrame h1 = valve(3, 9), h2 = valve(3, 10);
  s.prepare(h1, to, t0);
  s.prepare(h2, to, t0);
  EXPECT_EQ(s.outstanding(), 1u);
  EXPECT_EQ(s.counters().superseded, 1u);
  EXPECT_FALSE(s.on_ack(make_ack(h1, 1)));
  EXPECT_TRUE(s.on_ack(make_ack(h2, 2)));
}

TEST(ReliableSender, RejectsNonsenseOptions) {
  EXPECT_THROW(ReliableSender({"test", true, 0ms, 3}), std::invalid_argument);
  EXPECT_THROW(ReliableSender({"test", true, 1ms, -1}), std::invalid_argument);
}

// Two ends on loopback: `a` sends valve frames, `b` takes them.
struct Pair {
  std::vector<ValveFrame> applied;
  FrameLink a;
  FrameLink b;

  explicit Pair(std::chrono::nanoseconds resend = 3ms, int max_resends = 20)
      : a(UdpSocket::bind("127.0.0.1", 0), {"test.a", {0, 1}, {}, true, resend, max_resends},
          nullptr),
        b(UdpSocket::bind("127.0.0.1", 0),
          {"test.b", {0, 1}, {FrameType::valve}, true, resend, max_resends},
          [this](const Frame& f, const Ipv4Endpoint&) {
            applied.push_back(std::get<ValveFrame>(f));
          }) {}

  // Pumps both ends until `a` has nothing unacked: bounded in count and time.
  void settle(const char* what) {
    const auto deadline = Clock::now() + 5s;
    for (int i = 0; i < 20000 && Clock::now() < deadline; ++i) {
      b.pump(200us);
      a.pump(200us);
      if (a.outstanding() == 0) return;
    }
    FAIL() << what << ": still " << a.outstanding() << " frame(s) unacked after 5 s";
  }
};

TEST(FrameLink, DeliversAndAcknowledges) {
  Pair p;
  ASSERT_TRUE(p.a.send(valve(0, 4), p.b.local_endpoint()));
  p.settle("plain delivery");
  ASSERT_EQ(p.applied.size(), 1u);
  EXPECT_EQ(p.applied[0].header.step, 4);
  EXPECT_EQ(p.applied[0].on_time[1], 0.05);
  EXPECT_EQ(p.a.sender().counters().acked, 1u);
  EXPECT_EQ(p.a.sender().counters().resent, 0u);
  EXPECT_EQ(p.b.acks_sent(), 1u);
  EXPECT_EQ(p.b.receiver().total(), 0u);
}

TEST(FrameLink, LostFrameIsResentAndAppliedOnce) {
  Pair p;
  int transmissions = 0;
  p.a.set_loss([&](std::span<const std::uint8_t>) { return transmissions++ == 0; });
  ASSERT_TRUE(p.a.send(valve(1, 5), p.b.local_endpoint()));
  p.settle("after a lost frame");
  ASSERT_EQ(p.applied.size(), 1u);
  EXPECT_EQ(p.a.injected_losses(), 1u);
  EXPECT_GE(p.a.sender().counters().resent, 1u);
  EXPECT_EQ(p.a.sender().counters().lost, 0u);
}

TEST(FrameLink, LostAckMakesADuplicateThatIsAckedButNotApplied) {
  Pair p;
  int acks = 0;
  p.b.set_loss([&](std::span<const std::uint8_t>) { return acks++ == 0; });
  ASSERT_TRUE(p.a.send(valve(0, 6), p.b.local_endpoint()));
  p.settle("after a lost ack");
  EXPECT_EQ(p.applied.size(), 1u) << "the resend must not be applied twice";
  EXPECT_EQ(p.b.receiver().count(RejectReason::duplicate), 1u);
  EXPECT_EQ(p.b.acks_sent(), 2u);  // the first one was lost on the "wire"
  EXPECT_EQ(p.b.injected_losses(), 1u);
}

// A sender that restarts (a new process, a new ephemeral port) numbers its
// frames from 0 again: they must be taken as new, not as stale, while a
// stale frame from the same sender is still refused.
TEST(FrameLink, ASenderOnANewAddressRestartsTheSequences) {
  Pair p;
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(p.a.send(valve(0, k), p.b.local_endpoint()));
    p.settle("the first sender");
  }
  ASSERT_EQ(p.applied.size(), 5u);
  FrameLink restarted(UdpSocket::bind("127.0.0.1", 0), {"test.a2", {0, 1}, {}, true, 3ms, 20},
                      nullptr);
  ASSERT_TRUE(restarted.send(valve(0, 5), p.b.local_endpoint()));  // its sequence 0
  ASSERT_TRUE(restarted.send(valve(0, 6), p.b.local_endpoint()));  // 1
  const auto deadline = Clock::now() + 5s;
  for (int i = 0; i < 20000 && Clock::now() < deadline && p.applied.size() < 7; ++i) {
    p.b.pump(200us);
    restarted.pump(200us);
  }
  ASSERT_EQ(p.applied.size(), 7u) << "the restarted sender's frames were refused";
  EXPECT_EQ(p.applied[5].header.step, 5);
  EXPECT_EQ(p.applied[6].header.step, 6);
  EXPECT_EQ(p.b.receiver().count(RejectReason::stale), 0u);
  // The first sender again, with its sequence 5: new for the link again.
  ASSERT_TRUE(p.a.send(valve(0, 7), p.b.local_endpoint()));
  p.settle("the first sender again");
  EXPECT_EQ(p.applied.size(), 8u);
}

// Frames that alternate between two source addresses (a peer hopping
// ports, or someone replaying them from elsewhere) are each a sender change:
// all counted, but logged at most once a second, the first at once.
TEST(FrameLink, SenderChangesAreCountedAndLoggedAtMostOnceASecond) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(1000);
  sink->set_pattern("%v");
  spdlog::register_logger(std::make_shared<spdlog::logger>("test.hops", sink));
  std::vector<ValveFrame> applied;
  FrameLink b(
      UdpSocket::bind("127.0.0.1", 0), {"test.hops", {0}, {FrameType::valve}, false},
      [&](const Frame& f, const Ipv4Endpoint&) { applied.push_back(std::get<ValveFrame>(f)); });
  FrameLink one(UdpSocket::bind("127.0.0.1", 0), {"test.one", {0}, {}, false}, nullptr);
  FrameLink two(UdpSocket::bind("127.0.0.1", 0), {"test.two", {0}, {}, false}, nullptr);
  constexpr int kFrames = 40;
  const auto start = Clock::now();
  for (int k = 0; k < kFrames; ++k) {
    ASSERT_TRUE((k % 2 == 0 ? one : two).send(valve(0, k), b.local_endpoint()));
    const auto deadline = Clock::now() + 2s;
    for (int i = 0; i < 2000 && Clock::now() < deadline && applied.size() <= std::size_t(k); ++i) {
      b.pump(500us);
    }
  }
  const auto elapsed = Clock::now() - start;
  spdlog::drop("test.hops");
  ASSERT_EQ(applied.size(), std::size_t(kFrames)) << "each hop restarts the sequences";
  EXPECT_EQ(b.sender_changes(), std::uint64_t(kFrames - 1));
  std::size_t lines = 0;
  for (const std::string& l : sink->last_formatted()) {
    if (l.find("frames now come from") != std::string::npos) ++lines;
  }
  EXPECT_GE(lines, 1u) << "the first change is logged at once";
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(elapsed).count();
  EXPECT_LE(lines, std::size_t(seconds) + 1) << "more than one line a second";
}

TEST(FrameLink, GivesUpAfterMaxResendsWhenThePeerIsGone) {
  Pair p(1ms, 3);
  p.b.set_loss([](std::span<const std::uint8_t>) { return true; });  // every ack lost
  ASSERT_TRUE(p.a.send(valve(0, 7), p.b.local_endpoint()));
  const auto deadline = Clock::now() + 5s;
  for (int i = 0; i < 20000 && p.a.outstanding() > 0 && Clock::now() < deadline; ++i) {
    p.b.pump(200us);
    p.a.pump(200us);
  }
  EXPECT_EQ(p.a.outstanding(), 0u);
  EXPECT_EQ(p.a.sender().counters().lost, 1u);
  EXPECT_EQ(p.a.sender().counters().resent, 3u);
  EXPECT_EQ(p.applied.size(), 1u);
  EXPECT_EQ(p.b.receiver().count(RejectReason::duplicate), 3u);
}

TEST(FrameLink, GarbageIsCountedAndNeverApplied) {
  Pair p;
  auto rogue = UdpSocket::bind("127.0.0.1", 0);
  const std::vector<std::uint8_t> junk(40, 0x5A);
  auto frame = encode(valve(0, 1));
  frame[50] ^= 0x01;  // breaks the CRC
  ASSERT_TRUE(rogue.send_to(p.b.local_endpoint(), junk));
  ASSERT_TRUE(rogue.send_to(p.b.local_endpoint(), frame));
  auto unknown = encode(valve(9, 1));  // an agent b does not serve
  ASSERT_TRUE(rogue.send_to(p.b.local_endpoint(), unknown));
  for (int i = 0; i < 100 && p.b.receiver().total() < 3; ++i) p.b.pump(5ms);
  EXPECT_TRUE(p.applied.empty());
  EXPECT_EQ(p.b.receiver().count(RejectReason::bad_magic), 1u);
  EXPECT_EQ(p.b.receiver().count(RejectReason::bad_checksum), 1u);
  EXPECT_EQ(p.b.receiver().count(RejectReason::unknown_agent), 1u);
  EXPECT_EQ(p.b.acks_sent(), 0u);
}

// The end of a lockstep run: the receiver took the last frame, its ack was
// lost, and the sender resends. A receiver that stopped pumping at once
// would leave the sender waiting; one that lingers answers the resend.
TEST(FrameLink, LingerAnswersTheResendOfAFrameWhoseAckWasLost) {
  Pair p(3ms, 1000);
  int acks = 0;
  p.b.set_loss([&](std::span<const std::uint8_t>) { return acks++ < 2; });
  ASSERT_TRUE(p.a.send(valve(0, 9), p.b.local_endpoint()));
  for (int i = 0; i < 1000 && p.applied.empty(); ++i) p.b.pump(2ms);
  ASSERT_EQ(p.applied.size(), 1u);
  // Without b: a keeps resending into nothing.
  for (int i = 0; i < 10; ++i) p.a.pump(3ms);
  ASSERT_EQ(p.a.outstanding(), 1u) << "b's first ack was dropped, so a must still wait";

  // a pumps in its own thread (each link is used by one thread only).
  std::thread sender([&] {
    const auto deadline = Clock::now() + 5s;
    while (p.a.outstanding() > 0 && Clock::now() < deadline) p.a.pump(1ms);
  });
  const std::size_t heard = p.b.linger(50ms, 5s);
  sender.join();
  EXPECT_EQ(p.a.outstanding(), 0u) << "a lingering b acknowledges the resend";
  EXPECT_GE(heard, 1u);
  EXPECT_EQ(p.applied.size(), 1u) << "the resend is answered, not applied again";
  EXPECT_GE(p.b.receiver().count(RejectReason::duplicate), 1u);
  EXPECT_GE(p.b.acks_sent(), 3u);
}

// A peer that never stops (every ack lost, resends without end): linger
// ends at its bound, having heard it all along.
TEST(FrameLink, LingerEndsAtItsBoundWhenThePeerNeverFallsQuiet) {
  Pair p(2ms, 100000);
  p.b.set_loss([](std::span<const std::uint8_t>) { return true; });
  ASSERT_TRUE(p.a.send(valve(1, 3), p.b.local_endpoint()));
  std::atomic<bool> done{false};
  std::thread sender([&] {
    const auto deadline = Clock::now() + 10s;
    while (!done && Clock::now() < deadline) p.a.pump(1ms);
  });
  const auto started = Clock::now();
  const std::size_t heard = p.b.linger(100ms, 300ms);
  const auto took = Clock::now() - started;
  done = true;
  sender.join();
  EXPECT_GE(heard, 2u) << "the resends kept coming, so linger kept listening";
  // It listened until its bound, not until the first quiet 100 ms (there
  // was none), and it did end: well before the sender's own 10 s.
  EXPECT_GE(took, 300ms);
  EXPECT_LT(took, 5s);
  EXPECT_EQ(p.a.outstanding(), 1u);
  // And once nobody talks (what a sent before it stopped drained first),
  // linger hears nothing and returns.
  p.b.linger(20ms, 5s);
  EXPECT_EQ(p.b.linger(20ms, 5s), 0u);
}

TEST(FrameLink, RejectsAnAckAsATakenType) {
  EXPECT_THROW(FrameLink(UdpSocket::bind("127.0.0.1", 0), {"x", {0}, {FrameType::ack}}, nullptr),
               std::invalid_argument);
}

}  // namespace
}  // namespace smcpc::devices
