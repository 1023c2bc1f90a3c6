// Authenticated device frames (docs/protocol.md, "Authenticated frames"):
// two keyed links on 127.0.0.1, and what an attacker on the network can
// send them: plain frames, frames under another key, every single-bit
// change of a genuine datagram, and genuine datagrams replayed from another
// address. Nothing of that is applied; each is counted.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "smcpc/devices/frame_link.hpp"
#include "smcpc/devices/frame_mac.hpp"

namespace smcpc::devices {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Bytes = std::vector<std::uint8_t>;

FrameKeys keys(std::uint8_t seed) {
  FrameKeys k;
  for (int agent = 0; agent < 2; ++agent) {
    FrameKey key{};
    for (std::size_t i = 0; i < key.size(); ++i) {
      key[i] = static_cast<std::uint8_t>(seed + 31 * agent + 7 * i);
    }
    k.by_agent.push_back(key);
  }
  return k;
}

ValveFrame valve(std::uint16_t agent, std::int64_t step) {
  ValveFrame f;
  f.header.agent = agent;
  f.header.step = step;
  f.period = 0.2;
  f.valve_count = 6;
  f.on_time[2] = 0.04;
  return f;
}

FrameLinkOptions options(const char* name, std::vector<FrameType> takes, FrameKeys k) {
  FrameLinkOptions o;
  o.name = name;
  o.agents = {0, 1};
  o.takes = std::move(takes);
  // Long enough that no resend happens while an ack is on its way on
  // loopback, even under load: `wire` must hold each frame once, in order.
  o.resend_timeout = 500ms;
  o.max_resends = 20;
  o.keys = std::move(k);
  return o;
}

// `a` sends valve frames to `b`; both keyed with keys(1). Every datagram
// `a` puts on the wire is kept in `wire`.
struct KeyedPair {
  std::vector<ValveFrame> applied;
  std::vector<Bytes> wire;
  FrameLink a;
  FrameLink b;

  KeyedPair()
      : a(UdpSocket::bind("127.0.0.1", 0), options("mac.a", {}, keys(1)), nullptr),
        b(UdpSocket::bind("127.0.0.1", 0), options("mac.b", {FrameType::valve}, keys(1)),
          [this](const Frame& f, const Ipv4Endpoint&) {
            applied.push_back(std::get<ValveFrame>(f));
          }) {
    a.set_loss([this](std::span<const std::uint8_t> d) {
      wire.emplace_back(d.begin(), d.end());
      return false;
    });
  }

  // Bounded in count and time.
  void settle() {
    const auto deadline = Clock::now() + 5s;
    for (int i = 0; i < 20000 && Clock::now() < deadline; ++i) {
      b.pump(200us);
      a.pump(200us);
      if (a.outstanding() == 0) return;
    }
    FAIL() << "still " << a.outstanding() << " frame(s) unacked after 5 s";
  }

  // Pumps `b` until it has dropped `n` datagrams in all (or 2 s passed).
  void drain_until_dropped(std::uint64_t n) {
    const auto deadline = Clock::now() + 2s;
    for (int i = 0; i < 4000 && b.receiver().total() < n && Clock::now() < deadline; ++i) {
      b.pump(500us);
    }
  }
};

// A flood of frames without a valid MAC is dropped, and is not the peer:
// linger() ends after `quiet`, not at its bound (a forger could otherwise
// hold an end past its run).
TEST(FrameMac, ForgedFramesDoNotKeepALinkLingering) {
  KeyedPair p;
  auto forger = UdpSocket::bind("127.0.0.1", 0);
  std::atomic<bool> stop{false};
  std::atomic<int> sent{0};
  std::thread flood([&] {
    const auto plain = encode(valve(0, 1));
    Bytes frame(plain.begin(), plain.end());
    frame.resize(frame.size() + kMacSize, 0x5a);  // a trailer, not the MAC
    for (int i = 0; i < 2000 && !stop.load(); ++i) {
      if (forger.send_to(p.b.local_endpoint(), frame)) ++sent;
      std::this_thread::sleep_for(2ms);
    }
  });
  while (sent.load() < 5) std::this_thread::sleep_for(1ms);
  const auto start = Clock::now();
  p.b.linger(100ms, 3s);
  const auto took = Clock::now() - start;
  stop.store(true);
  flood.join();
  EXPECT_GE(p.b.receiver().count(RejectReason::bad_mac), 1u) << "the flood never arrived";
  EXPECT_LT(took, 2s) << "forged frames kept the link lingering";
}

TEST(FrameMac, KeyedLinksDeliverAndAcknowledgeWithATrailer) {
  KeyedPair p;
  ASSERT_TRUE(p.a.send(valve(1, 3), p.b.local_endpoint()));
  p.settle();
  ASSERT_EQ(p.applied.size(), 1u);
  EXPECT_EQ(p.applied[0].header.step, 3);
  EXPECT_EQ(p.a.sender().counters().acked, 1u) << "the ack is authenticated too";
  ASSERT_EQ(p.wire.size(), 1u);
  EXPECT_EQ(p.wire[0].size(), kValveFrameSize + kMacSize);
  // The trailer is the HMAC of the plain frame under agent 1's key.
  const std::span<const std::uint8_t> frame(p.wire[0].data(), kValveFrameSize);
  const FrameMac mac = frame_mac(*keys(1).of(1), frame);
  EXPECT_TRUE(std::equal(mac.begin(), mac.end(), p.wire[0].begin() + kValveFrameSize));
  EXPECT_EQ(p.b.receiver().total(), 0u);
}

TEST(FrameMac, PlainAndOtherKeyFramesAreDroppedAsBadMac) {
  KeyedPair p;
  FrameLink plain(UdpSocket::bind("127.0.0.1", 0), options("mac.plain", {}, {}), nullptr);
  FrameLink other(UdpSocket::bind("127.0.0.1", 0), options("mac.other", {}, keys(99)), nullptr);
  ASSERT_TRUE(plain.send(valve(0, 1), p.b.local_endpoint()));
  ASSERT_TRUE(other.send(valve(0, 1), p.b.local_endpoint()));
  p.drain_until_dropped(2);
  EXPECT_TRUE(p.applied.empty());
  EXPECT_EQ(p.b.receiver().count(RejectReason::bad_mac), 2u);
  EXPECT_EQ(p.b.acks_sent(), 0u) << "nothing unauthenticated is answered";
}

TEST(FrameMac, EverySingleBitFlipOfAGenuineDatagramIsDropped) {
  KeyedPair p;
  ASSERT_TRUE(p.a.send(valve(0, 2), p.b.local_endpoint()));
  p.settle();
  ASSERT_EQ(p.applied.size(), 1u);
  const Bytes genuine = p.wire.at(0);
  auto rogue = UdpSocket::bind("127.0.0.1", 0);
  std::uint64_t sent = 0;
  for (std::size_t bit = 0; bit < 8 * genuine.size(); ++bit) {
    Bytes d = genuine;
    d[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    ASSERT_TRUE(rogue.send_to(p.b.local_endpoint(), d));
    ++sent;
    if (sent % 64 == 0) p.drain_until_dropped(sent);  // keep the socket buffer small
  }
  p.drain_until_dropped(sent);
  EXPECT_EQ(p.applied.size(), 1u);
  EXPECT_EQ(p.b.receiver().count(RejectReason::bad_mac), sent);
}

// Without keys a sender on a new address restarts the sequences, so a frame
// replayed from anywhere else would be new. With keys it is stale (or, the
// newest, a duplicate): acked again at most, never applied again.
TEST(FrameMac, GenuineDatagramsReplayedFromAnotherAddressAreNotApplied) {
  KeyedPair p;
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(p.a.send(valve(0, k), p.b.local_endpoint()));
    p.settle();
  }
  ASSERT_EQ(p.applied.size(), 4u);
  ASSERT_EQ(p.wire.size(), 4u) << "a resend would make wire[3] other than the newest frame";
  auto replayer = UdpSocket::bind("127.0.0.1", 0);
  ASSERT_TRUE(replayer.send_to(p.b.local_endpoint(), p.wire.at(0)));  // old
  ASSERT_TRUE(replayer.send_to(p.b.local_endpoint(), p.wire.at(3)));  // the newest
  p.drain_until_dropped(2);
  EXPECT_EQ(p.applied.size(), 4u) << "a replayed frame was applied";
  EXPECT_EQ(p.b.receiver().count(RejectReason::stale), 1u);
  EXPECT_EQ(p.b.receiver().count(RejectReason::duplicate), 1u);
  EXPECT_EQ(p.b.receiver().count(RejectReason::bad_mac), 0u) << "the replays were genuine";
}

// A keyed sender that restarts numbers from the wall clock: newer than its
// previous life's frames, so they are taken though the receiver forgot
// nothing.
TEST(FrameMac, ARestartedKeyedSenderIsAccepted) {
  KeyedPair p;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(p.a.send(valve(0, k), p.b.local_endpoint()));
    p.settle();
  }
  std::this_thread::sleep_for(20ms);  // more ms than frames sent
  FrameLink restarted(UdpSocket::bind("127.0.0.1", 0), options("mac.a2", {}, keys(1)), nullptr);
  ASSERT_TRUE(restarted.send(valve(0, 3), p.b.local_endpoint()));
  const auto deadline = Clock::now() + 5s;
  for (int i = 0; i < 20000 && Clock::now() < deadline && restarted.outstanding() > 0; ++i) {
    p.b.pump(200us);
    restarted.pump(200us);
  }
  ASSERT_EQ(p.applied.size(), 4u) << "the restarted sender's frame was refused";
  EXPECT_EQ(p.applied[3].header.step, 3);
  EXPECT_EQ(p.b.receiver().count(RejectReason::stale), 0u);
}

// One key per agent serves both directions, so a link's own ack, sent back
// to it, verifies. It answers nothing the link sent, and must not move the
// ack sequence ahead of the peer's real acks.
TEST(FrameMac, ALinksOwnAckReflectedBackIsDropped) {
  KeyedPair p;
  std::vector<Bytes> acks;
  p.b.set_loss([&](std::span<const std::uint8_t> d) {
    acks.emplace_back(d.begin(), d.end());
    return false;
  });
  ASSERT_TRUE(p.a.send(valve(0, 1), p.b.local_endpoint()));
  p.settle();
  ASSERT_EQ(acks.size(), 1u);
  auto reflector = UdpSocket::bind("127.0.0.1", 0);
  ASSERT_TRUE(reflector.send_to(p.b.local_endpoint(), acks[0]));
  p.drain_until_dropped(1);
  EXPECT_EQ(p.b.receiver().count(RejectReason::unexpected_type), 1u);
  EXPECT_EQ(p.b.receiver().count(RejectReason::bad_mac), 0u) << "the reflected ack is genuine";
  // a, which did send a valve frame, takes the same ack as the duplicate it is.
  ASSERT_TRUE(reflector.send_to(p.a.local_endpoint(), acks[0]));
  const auto deadline = Clock::now() + 2s;
  for (int i = 0; i < 4000 && p.a.receiver().total() < 1 && Clock::now() < deadline; ++i) {
    p.a.pump(500us);
  }
  EXPECT_EQ(p.a.receiver().count(RejectReason::duplicate), 1u);
}

TEST(FrameMac, VerifiedFrameNeedsRoomForAHeaderAndAKeyForTheAgent) {
  const FrameKeys k = keys(5);
  const Bytes frame = [] {
    const auto e = encode(valve(0, 1));
    return Bytes(e.begin(), e.end());
  }();
  Bytes sealed = frame;
  const FrameMac mac = frame_mac(*k.of(0), frame);
  sealed.insert(sealed.end(), mac.begin(), mac.end());
  const auto ok = verified_frame(k, sealed);
  ASSERT_TRUE(ok.has_value());
  EXPECT_EQ(ok->size(), frame.size());
  EXPECT_FALSE(verified_frame(k, std::span<const std::uint8_t>(sealed.data(), kMacSize + 3)));
  // Agent 7 has no key: nothing can verify, whatever the trailer.
  const auto e7 = encode(valve(7, 1));
  Bytes unknown(e7.begin(), e7.end());
  const FrameMac mac0 = frame_mac(*k.of(0), unknown);
  unknown.insert(unknown.end(), mac0.begin(), mac0.end());
  EXPECT_FALSE(verified_frame(k, unknown).has_value());
  // A trailer of another frame does not verify this one.
  Bytes swapped = frame;
  const auto e2 = encode(valve(0, 2));
  const FrameMac other = frame_mac(*k.of(0), Bytes(e2.begin(), e2.end()));
  swapped.insert(swapped.end(), other.begin(), other.end());
  EXPECT_FALSE(verified_frame(k, swapped).has_value());
}

TEST(FrameMac, AKeyedLinkNeedsAKeyForEveryAgentItServes) {
  FrameKeys one;
  one.by_agent.resize(1);  // agent 0 only; the link serves 0 and 1
  EXPECT_THROW(FrameLink(UdpSocket::bind("127.0.0.1", 0), options("mac.short", {}, one), nullptr),
               std::invalid_argument);
}

}  // namespace
}  // namespace smcpc::devices
