// The clock-offset estimate (runtime/clock_offset.hpp) against two
// simulated clocks whose true offset the test knows: statuses cross a
// network with a base delay plus random queueing, both ways.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "smcpc/runtime/clock_offset.hpp"

namespace smcpc::runtime {
namespace {

// Readings of `n` statuses each way between a process whose clock is
// `theta` ahead of the plant's: delays of `base_in` / `base_out` plus
// exponential queueing with mean `queue`.
struct TwoClocks {
  double theta, base_in, base_out, queue;
  std::mt19937 rng{7};
  OneWayReadings here{}, at_plant{};

  void exchange(int n) {
    std::exponential_distribution<double> q(1.0 / queue);
    for (int i = 0; i < n; ++i) {
      const double t = i * 0.2;  // true time of sending
      // plant -> process: sent_s on the plant's clock (true time), arrival on ours.
      here.add("plant", (t + base_in + q(rng) + theta) - t);
      // process -> plant: sent_s on our clock, arrival on the plant's.
      at_plant.add("cloud-node/cloud-b", (t + base_out + q(rng)) - (t + theta));
    }
  }
  ClockOffset estimate() const {
    return estimate_offset(*here.smallest("plant"), *at_plant.smallest("cloud-node/cloud-b"));
  }
};

TEST(ClockOffset, EqualDelaysGiveTheOffsetWithinTheQueueingLeftInTheMinimum) {
  TwoClocks c{0.050, 0.0005, 0.0005, 0.002};
  c.exchange(32);
  const auto e = c.estimate();
  EXPECT_NEAR(e.offset_s, 0.050, 0.0005);
  EXPECT_LE(std::abs(e.offset_s - 0.050), e.error_s) << "the bound holds the truth";
  EXPECT_LT(e.error_s, 0.002) << "half the smallest round trip: base delay plus little queueing";
}

TEST(ClockOffset, TheBoundHoldsTheTruthWhenTheDelaysDiffer) {
  for (const double theta : {-0.2, -0.013, 0.0, 0.004, 0.35}) {
    TwoClocks c{theta, 0.0001, 0.0040, 0.001};
    c.exchange(32);
    const auto e = c.estimate();
    EXPECT_LE(std::abs(e.offset_s - theta), e.error_s + 1e-12) << "theta " << theta;
    // Unequal delays bias the estimate by half their difference, 1.95 ms.
    EXPECT_NEAR(e.offset_s, theta - (0.0040 - 0.0001) / 2, 0.001) << "theta " << theta;
  }
}

TEST(ClockOffset, AClockThatStepsIsFollowedOnceTheWindowHasForgottenItsOldReadings) {
  TwoClocks c{0.0, 0.0005, 0.0005, 0.001};
  c.exchange(40);
  EXPECT_NEAR(c.estimate().offset_s, 0.0, 0.001);
  c.theta = -0.080;  // the process's clock steps 80 ms back (a time service caught it)
  c.exchange(OneWayReadings::kDefaultWindow);
  EXPECT_NEAR(c.estimate().offset_s, -0.080, 0.001);
}

// Readings from both sides of a clock step can add up to a negative round
// trip: the bound then says how inconsistent they are, never "exact".
TEST(ClockOffset, ANegativeRoundTripGivesABoundAsLargeAsTheInconsistency) {
  const auto e = estimate_offset(-0.010, 0.004);
  EXPECT_DOUBLE_EQ(e.offset_s, -0.007);
  EXPECT_DOUBLE_EQ(e.error_s, 0.003);
}

TEST(OneWayReadings, KeepsTheSmallestOfTheWindowPerSender) {
  OneWayReadings r(3);
  EXPECT_FALSE(r.smallest("a").has_value());
  r.add("a", 0.5);
  r.add("a", 0.1);
  r.add("b", 0.7);
  r.add("a", 0.3);
  EXPECT_EQ(*r.smallest("a"), 0.1);
  r.add("a", 0.4);  // 0.5 leaves; 0.1 still in
  EXPECT_EQ(*r.smallest("a"), 0.1);
  r.add("a", 0.6);  // 0.1 leaves
  EXPECT_EQ(*r.smallest("a"), 0.3);
  const auto all = r.readings(10);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0], (bus::ClockReading{"a", 0.3}));
  EXPECT_EQ(all[1], (bus::ClockReading{"b", 0.7}));
  EXPECT_EQ(r.readings(1).size(), 1u);
  EXPECT_EQ(reading_of(all, "b"), 0.7);
  EXPECT_FALSE(reading_of(all, "c").has_value());
  EXPECT_THROW(OneWayReadings(0), std::invalid_argument);
}

}  // namespace
}  // namespace smcpc::runtime
