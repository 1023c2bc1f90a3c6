// The VICON model: noise statistics, dropouts, reproducibility.

#include "smcpc/devices/measurement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "expect_throw_message.hpp"

namespace smcpc::devices {
namespace {

using testing::expect_invalid_argument;

const BodyState kState{1.25, 0.5, 0.3, 0.01, 0.02, 0.03};

TEST(Measurement, DefaultsArePerfect) {
  ViconModel vicon;
  for (int k = 0; k < 1000; ++k) {
    const std::optional<Pose3> p = vicon.measure(kState);
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(p->x, kState.x);
    EXPECT_EQ(p->y, kState.y);
    EXPECT_EQ(p->phi, kState.phi);
  }
}

TEST(Measurement, NoiseHasZeroMeanAndTheGivenSigma) {
  ViconModel vicon({1e-3, 2e-3, 3e-3, 0.0, 11});
  const int n = 20000;
  const double sigma[3] = {1e-3, 2e-3, 3e-3};
  const double truth[3] = {kState.x, kState.y, kState.phi};
  double sum[3] = {}, sq[3] = {}, cross = 0;
  for (int k = 0; k < n; ++k) {
    const std::optional<Pose3> p = vicon.measure(kState);
    ASSERT_TRUE(p.has_value());
    const double e[3] = {p->x - truth[0], p->y - truth[1], p->phi - truth[2]};
    for (int i = 0; i < 3; ++i) {
      sum[i] += e[i];
      sq[i] += e[i] * e[i];
    }
    cross += e[0] * e[1];
  }
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("axis " + std::to_string(i));
    const double mean = sum[i] / n;
    EXPECT_NEAR(mean, 0.0, 4 * sigma[i] / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(sq[i] / n - mean * mean), sigma[i], 4 * sigma[i] / std::sqrt(2.0 * n));
  }
  // x and y noise independent: correlation within a few 1 / sqrt(n).
  EXPECT_NEAR(cross / n / (sigma[0] * sigma[1]), 0.0, 4.0 / std::sqrt(n));
}

TEST(Measurement, DropoutFractionMatchesTheProbability) {
  for (const double p : {0.0, 0.1, 0.5, 1.0}) {
    ViconModel vicon({0.0, 0.0, 0.0, p, 5});
    const int n = 20000;
    int lost = 0;
    for (int k = 0; k < n; ++k) lost += vicon.measure(kState).has_value() ? 0 : 1;
    if (p == 0.0 || p == 1.0) {
      EXPECT_EQ(lost, static_cast<int>(p * n));
    } else {
      EXPECT_NEAR(static_cast<double>(lost) / n, p, 4 * std::sqrt(p * (1 - p) / n)) << p;
    }
  }
}

TEST(Measurement, SameSeedGivesTheSameFramesAndAnotherSeedOthers) {
  const auto frames = [](std::uint64_t seed) {
    ViconModel vicon({1e-3, 1e-3, 2e-3, 0.2, seed});
    std::vector<double> out;
    for (int k = 0; k < 200; ++k) {
      const std::optional<Pose3> p = vicon.measure(kState);
      out.push_back(p ? p->x : -1.0);
      out.push_back(p ? p->phi : -1.0);
    }
    return out;
  };
  EXPECT_EQ(frames(9), frames(9));
  EXPECT_NE(frames(9), frames(10));
}

TEST(Measurement, RejectsBadNoise) {
  expect_invalid_argument([] { ViconModel({-1e-3, 0, 0, 0, 0}); }, {"sigma_x"});
  expect_invalid_argument(
      [] {
        ViconModel({0, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0});
      },
      {"sigma_y"});
  expect_invalid_argument([] { ViconModel({0, 0, -1, 0, 0}); }, {"sigma_phi", "[rad]"});
  expect_invalid_argument([] { ViconModel({0, 0, 0, 1.5, 0}); }, {"dropout_probability"});
}

}  // namespace
}  // namespace smcpc::devices
