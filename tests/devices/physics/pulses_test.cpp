// Valve pulses: width, minimum pulse, clamping and the realised mean wrench.

#include "smcpc/devices/pulses.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "expect_throw_message.hpp"

namespace smcpc::devices {
namespace {

using testing::expect_invalid_argument;

TEST(Pulse, MinimumPulseRuleAtItsBoundaries) {
  const double m = 0.005;  // min pulse [s]
  const double T = 0.2;
  EXPECT_EQ(shape_on_time(0.0, m, T), 0.0);
  EXPECT_EQ(shape_on_time(std::nextafter(m / 2, 0.0), m, T), 0.0);  // just below half: shut
  EXPECT_EQ(shape_on_time(m / 2, m, T), m);                         // half: rounds up
  EXPECT_EQ(shape_on_time(0.004, m, T), m);
  EXPECT_EQ(shape_on_time(std::nextafter(m, 0.0), m, T), m);
  EXPECT_EQ(shape_on_time(m, m, T), m);
  EXPECT_EQ(shape_on_time(0.0051, m, T), 0.0051);  // above: unchanged
  EXPECT_EQ(shape_on_time(0.1234, m, T), 0.1234);
  // Without a minimum pulse every width passes.
  EXPECT_EQ(shape_on_time(1e-7, 0.0, T), 1e-7);
}

TEST(Pulse, OnTimesAreClampedToThePeriod) {
  const double T = 0.2;
  EXPECT_EQ(shape_on_time(T, 0.005, T), T);
  EXPECT_EQ(shape_on_time(0.3, 0.005, T), T);
  EXPECT_EQ(shape_on_time(-0.01, 0.005, T), 0.0);
  EXPECT_EQ(shape_on_time(std::numeric_limits<double>::quiet_NaN(), 0.005, T), 0.0);
  EXPECT_EQ(shape_on_time(std::numeric_limits<double>::infinity(), 0.005, T), 0.0);
  // A minimum pulse longer than the period: half of it or more opens the
  // valve for the whole period, less keeps it shut.
  EXPECT_EQ(shape_on_time(0.16, 0.3, T), T);
  EXPECT_EQ(shape_on_time(0.149, 0.3, T), 0.0);
}

TEST(Pulse, OnTimeIsTheForceFractionOfThePeriod) {
  const ThrusterLayout layout = paper_layout();  // 0.25 N, 5 ms
  const double T = 0.2;
  const std::vector<double> f{0.0, 0.25, 0.125, 0.3, 0.004, 0.0025};
  const ValvePulses p = modulate_pulses(f, layout, T);
  EXPECT_EQ(p.period, T);
  ASSERT_EQ(p.on_time.size(), 6u);
  EXPECT_EQ(p.on_time[0], 0.0);
  EXPECT_DOUBLE_EQ(p.on_time[1], 0.2);    // fully open
  EXPECT_DOUBLE_EQ(p.on_time[2], 0.1);    // half
  EXPECT_DOUBLE_EQ(p.on_time[3], 0.2);    // above force_i: fully open
  EXPECT_DOUBLE_EQ(p.on_time[4], 0.005);  // 0.004 N -> 3.2 ms, >= 2.5 ms: one min pulse
  EXPECT_EQ(p.on_time[5], 0.0);           // 0.0025 N -> 2 ms, < 2.5 ms: shut
}

TEST(Pulse, MeanWrenchIsTheOnTimeWeightedThrusterWrench) {
  const ThrusterLayout layout = paper_layout();
  const double T = 0.2;
  // Thruster 1 half open, 2 fully, 5 a quarter: by hand
  //   f_xb = 0.25 - 0.25/4, f_yb = 0.125, f_T = 0.0375 + 0.0375/4.
  ValvePulses p{{0.1, 0.2, 0.0, 0.0, 0.05, 0.0}, T};
  const Eigen::Vector3d w = mean_body_wrench(p, layout);
  EXPECT_NEAR(w.x(), 0.1875, 1e-15);
  EXPECT_NEAR(w.y(), 0.125, 1e-15);
  EXPECT_NEAR(w.z(), 0.046875, 1e-15);
}

TEST(Pulse, RealisedWrenchEqualsTheAllocationAboveTheMinimumPulse) {
  const Allocator alloc(paper_layout());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int away = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Eigen::Matrix<double, 6, 1> s;
    for (int i = 0; i < 6; ++i) s[i] = u(rng);
    const AllocationResult r = alloc.allocate(alloc.matrix() * s, 0.0);
    const ValvePulses p = modulate_pulses(r, alloc.layout(), 0.2);
    bool clipped = false;
    for (std::size_t i = 0; i < 6; ++i) {
      const double want = r.valve_force[i] / 0.25 * 0.2;
      clipped = clipped || (want > 0.0 && want < 0.005);
    }
    if (clipped) {
      ++away;
      continue;
    }
    EXPECT_LE((mean_body_wrench(p, alloc.layout()) - r.achieved_body).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_LT(away, 500);
  // A 1 ms pulse on thruster 1 is dropped: the realised f_yb is 0, not
  // 0.25 * 1/200; a 4 ms one becomes 5 ms: 0.25 * 5/200.
  const AllocationResult small = alloc.allocate({0.0, 0.25 * 0.001 / 0.2, 0.0}, 0.0);
  EXPECT_NEAR(small.achieved_body.y(), 0.00125, 1e-12);
  EXPECT_EQ(mean_body_wrench(modulate_pulses(small, alloc.layout(), 0.2), alloc.layout()).y(), 0.0);
  const AllocationResult mid = alloc.allocate({0.0, 0.25 * 0.004 / 0.2, 0.0}, 0.0);
  EXPECT_NEAR(mean_body_wrench(modulate_pulses(mid, alloc.layout(), 0.2), alloc.layout()).y(),
              0.25 * 0.005 / 0.2, 1e-15);
}

TEST(Pulse, RejectsMismatchedSizesAndBadPeriods) {
  const ThrusterLayout layout = paper_layout();
  const std::vector<double> five(5, 0.1);
  const std::vector<double> six(6, 0.1);
  expect_invalid_argument([&] { modulate_pulses(five, layout, 0.2); },
                          {"5 entries", "6 thrusters"});
  expect_invalid_argument([&] { modulate_pulses(six, layout, 0.0); }, {"period"});
  expect_invalid_argument([&] { modulate_pulses(six, layout, -1.0); }, {"period"});
  expect_invalid_argument(
      [&] {
        mean_body_wrench(ValvePulses{five, 0.2}, layout);
      },
      {"on_time", "5 entries"});
}

}  // namespace
}  // namespace smcpc::devices
