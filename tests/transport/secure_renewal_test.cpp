// DdsBus::renew_participant() and stalled_handshakes() under DDS Security
// (docs/security.md#fast-dds): a participant made anew is authenticated and
// matched again, with the handlers it had; a handshake that cannot end is
// counted as stalled; a plain bus has neither.

#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <stdio.h>
#include <stdlib.h>

#include <array>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "smcpc/security/keyed_name.hpp"
#include "smcpc/security/security_dir.hpp"
#include "smcpc/transport/dds_bus.hpp"
#include "smcpc/transport/factory.hpp"

namespace smcpc::transport {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Domains of their own (DDS Security documents allow 0..230 on Cyclone DDS).
constexpr int kRenewDomain = 227;
constexpr int kStallDomain = 228;
constexpr int kPlainDomain = 229;
constexpr auto kTimeout = 30s;

// Statuses a bus received, by the process name in them.
class Inbox {
 public:
  void push(const bus::StatusSample& s) {
    const std::lock_guard<std::mutex> lock(mutex_);
    names_.push_back(s.process);
  }
  bool has(const std::string& name) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& n : names_) {
      if (n == name) return true;
    }
    return false;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> names_;
};

class SecureRenewal : public testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = testing::TempDir() + "smcpc_renewal_XXXXXX";
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A security directory for `domain` whose members may publish and read
  // every topic in the default partition.
  void make_security(int domain, const std::vector<std::string>& ids) {
    security::Plan plan;
    plan.domain_id = domain;
    plan.subject_key = security::random_hex(16);
    for (const auto& id : ids) {
      security::Member m;
      m.id = id;
      for (const Topic t : bus::kTopics) {
        m.publish.push_back({std::string(topic_name(t)), {}});
        m.subscribe.push_back({std::string(topic_name(t)), {}});
      }
      plan.members.push_back(std::move(m));
    }
    security::write_security_dir(plan, dir_);
  }

  // DDS Security makes the first 47 bits of a participant's GUID from the
  // SHA-256 of its certificate's subject (DER), and the participant with
  // the smaller GUID begins the handshake (both vendors).
  std::array<unsigned char, 32> subject_digest(const std::string& id) const {
    std::array<unsigned char, 32> md{};
    FILE* f = fopen(security::identity_files(dir_, id).identity_certificate.c_str(), "r");
    if (f == nullptr) return md;
    X509* cert = PEM_read_X509(f, nullptr, nullptr, nullptr);
    fclose(f);
    unsigned int n = 0;
    if (cert != nullptr) X509_NAME_digest(X509_get_subject_name(cert), EVP_sha256(), md.data(), &n);
    X509_free(cert);
    return md;
  }

  DdsOptions options(int domain, const std::string& id, bool secure) const {
    DdsOptions o;
    o.domain_id = domain;
    o.qos = QosPolicy::defaults(16);
    o.limits.agent_count = 16;
    if (secure) {
      const auto f = security::identity_files(dir_, id);
      o.security = SecurityFiles{f.identity_ca.string(), f.identity_certificate.string(),
                                 f.private_key.string(), f.permissions_ca.string(),
                                 f.governance.string(),  f.permissions.string()};
    }
    return o;
  }

  static std::unique_ptr<DdsBus> bus_of(const std::string& vendor, const DdsOptions& o) {
    auto b = make_bus(vendor, o);
    auto* d = dynamic_cast<DdsBus*>(b.get());
    if (d == nullptr) return nullptr;
    b.release();
    return std::unique_ptr<DdsBus>(d);
  }

  // Publishes a status named `name` from `from` until `to` has it (bounded).
  static bool deliver(DdsBus& from, const Inbox& to, const std::string& name) {
    const auto end = Clock::now() + kTimeout;
    for (int i = 0; i < 3000 && Clock::now() < end; ++i) {
      bus::StatusSample s{};
      s.process = name;
      from.publish(s);
      if (to.has(name)) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  fs::path dir_;
};

TEST_F(SecureRenewal, ARenewedParticipantIsMatchedAgainWithItsHandlers) {
  make_security(kRenewDomain, {"a", "b", "c"});
  // Before the buses, whose delivery threads call into them until deleted.
  Inbox at_a, at_b;
  std::mutex mutex;
  std::vector<bus::Step> steps;
  auto a = bus_of("fastdds", options(kRenewDomain, "a", true));
  auto b = bus_of("fastdds", options(kRenewDomain, "b", true));
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  a->subscribe(bus::Handler<bus::StatusSample>([&](const auto& s) { at_a.push(s); }));
  b->subscribe(bus::Handler<bus::StatusSample>([&](const auto& s) { at_b.push(s); }));
  ASSERT_TRUE(deliver(*a, at_b, "a before")) << "the secure pair never matched";
  EXPECT_EQ(a->stalled_handshakes(0ns), 0) << "the handshake ended, yet counts as open";

  ASSERT_TRUE(a->renew_participant());
  // The new participant has its handshake with b to make, and b forgets the
  // old one: status flows again both ways, through a's old handler too.
  EXPECT_TRUE(deliver(*a, at_b, "a after")) << "b never heard the renewed participant";
  EXPECT_TRUE(deliver(*b, at_a, "b after")) << "the renewed participant lost its handler";
  EXPECT_EQ(a->stalled_handshakes(0ns), 0);
  EXPECT_EQ(b->stalled_handshakes(0ns), 0) << "b still waits on the old participant";
  // Two statuses writers only: b's own and the new a's (the old one is gone).
  const auto end = Clock::now() + kTimeout;
  while (b->matched_writers(Topic::status) != 2 && Clock::now() < end) {
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(b->matched_writers(Topic::status), 2);

  // A new participant, not the old one kept: its writers start empty, so a
  // late reader of the transient-local poses gets what a wrote after the
  // renewal only (the old writer would have handed it step 1 first).
  ASSERT_TRUE(a->renew_participant());
  bus::PoseSample pose{};
  pose.step = 1;
  a->publish(pose);  // into the writer about to go
  ASSERT_TRUE(a->renew_participant());
  auto c = bus_of("fastdds", options(kRenewDomain, "c", true));
  ASSERT_NE(c, nullptr);
  c->subscribe(bus::Handler<bus::PoseSample>([&](const bus::PoseSample& p) {
    const std::lock_guard<std::mutex> lock(mutex);
    steps.push_back(p.step);
  }));
  ASSERT_TRUE(c->wait_for_writers(Topic::pose, 3, kTimeout)) << "a, b and c's own pose writers";
  pose.step = 2;
  a->publish(pose);
  const auto until = Clock::now() + kTimeout;
  for (bool got = false; !got && Clock::now() < until;) {
    std::this_thread::sleep_for(10ms);
    const std::lock_guard<std::mutex> lock(mutex);
    got = !steps.empty();
  }
  const std::lock_guard<std::mutex> lock(mutex);
  ASSERT_FALSE(steps.empty()) << "c never heard a's pose";
  EXPECT_EQ(steps.front(), 2) << "the renewed participant kept its old writer's history";
}

// A handshake that secure Fast DDS 2.9 begins with secure Cyclone DDS 0.10
// never ends (docs/security.md#mixed-vendors): Cyclone DDS cannot read the
// request and drops it, and neither refuses the other. So Fast DDS's
// handshake with the Cyclone participant stays open. Fast DDS begins when
// its GUID is the smaller: the subjects' keys are drawn until it is.
TEST_F(SecureRenewal, AHandshakeThatNeverEndsIsCountedAsStalled) {
  for (int i = 0; i < 64; ++i) {
    fs::remove_all(dir_);
    make_security(kStallDomain, {"fast", "cyclone"});
    const auto fast = subject_digest("fast");
    const auto cyclone = subject_digest("cyclone");
    ASSERT_NE(fast, (std::array<unsigned char, 32>{})) << "no certificate for fast";
    if (std::memcmp(fast.data(), cyclone.data(), fast.size()) < 0) break;
  }
  ASSERT_LT(std::memcmp(subject_digest("fast").data(), subject_digest("cyclone").data(), 32), 0);
  auto fast = bus_of("fastdds", options(kStallDomain, "fast", true));
  auto cyclone = bus_of("cyclonedds", options(kStallDomain, "cyclone", true));
  ASSERT_NE(fast, nullptr);
  ASSERT_NE(cyclone, nullptr);
  const auto end = Clock::now() + kTimeout;
  while (fast->stalled_handshakes(2s) == 0 && Clock::now() < end) {
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(fast->stalled_handshakes(2s), 1);
  EXPECT_EQ(fast->stalled_handshakes(kTimeout * 10), 0) << "the age is not looked at";
  EXPECT_EQ(cyclone->stalled_handshakes(0ns), 0) << "Cyclone DDS has no such count";
  // Cyclone DDS cannot read the request, and counts the failure (its log).
  const auto refused = cyclone->rejected_participants();
  ASSERT_TRUE(refused.has_value());
  EXPECT_GE(*refused, 1u);
  EXPECT_FALSE(cyclone->renew_participant()) << "Cyclone DDS needs no renewal";
}

TEST_F(SecureRenewal, PlainBusesHaveNoHandshakesToRenew) {
  Inbox at_b;  // before the buses, whose delivery threads call into it
  auto a = bus_of("fastdds", options(kPlainDomain, "a", false));
  auto b = bus_of("fastdds", options(kPlainDomain, "b", false));
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  ASSERT_TRUE(a->wait_for_writers(Topic::status, 0, 1s));
  b->subscribe(bus::Handler<bus::StatusSample>([&](const auto& s) { at_b.push(s); }));
  ASSERT_TRUE(deliver(*a, at_b, "plain"));
  // Discovered, never authenticated (there is nothing to authenticate).
  EXPECT_EQ(a->stalled_handshakes(0ns), 0);
  EXPECT_FALSE(a->renew_participant());
}

}  // namespace
}  // namespace smcpc::transport
