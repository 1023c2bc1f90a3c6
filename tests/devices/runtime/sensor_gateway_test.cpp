// The sensor gateway core: stamping by capture time, occluded and missing
// frames, late and early frames (rules in sensor_gateway_core.hpp).

#include "smcpc/runtime/sensor_gateway_core.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "smcpc/transport/inprocess_bus.hpp"

namespace smcpc::runtime {
namespace {

constexpr double kT = 0.2;

devices::PoseFrame frame(std::uint16_t agent, double t, double x, bool occluded = false) {
  devices::PoseFrame f;
  f.header.agent = agent;
  f.header.step = 12345;  // deliberately wrong: stamping uses the capture time
  f.capture_time = t;
  if (!occluded) {
    f.x = x;
    f.y = -x;
    f.phi = 0.5 * x;
  }
  f.occluded = occluded;
  return f;
}

struct Fixture {
  transport::InProcessBus bus;
  std::vector<PoseSample> published;
  SensorGatewayCore gateway;

  Fixture() : gateway({{0, "abs1"}, {1, "abs2"}}, {kT, 100.0, 0, 8}, bus) {
    bus.subscribe(Handler<PoseSample>([this](const PoseSample& p) { published.push_back(p); }));
  }

  // The relay's 100 Hz stream for step k: 20 frames from kT, x = 100 k + j.
  void stream(std::uint16_t agent, Step k, int skip_j = -1, int occlude_j = -1) {
    for (int j = 0; j < 20; ++j) {
      if (j == skip_j) continue;
      gateway.on_frame(frame(agent, static_cast<double>(k) * kT + j * 0.01,
                             100.0 * static_cast<double>(k) + j, j == occlude_j));
    }
  }
};

TEST(SensorGatewayCore, OneSamplePerStepStampedWithTheBoundaryFrame) {
  Fixture f;
  for (Step k = 0; k < 4; ++k) {
    f.stream(0, k);
    f.stream(1, k);
    EXPECT_EQ(f.gateway.publish(k), 2u);
  }
  ASSERT_EQ(f.published.size(), 8u);
  for (std::size_t n = 0; n < f.published.size(); ++n) {
    const auto& p = f.published[n];
    const Step k = static_cast<Step>(n / 2);
    EXPECT_EQ(p.agent, n % 2);
    EXPECT_EQ(p.step, k);
    EXPECT_EQ(p.x, 100.0 * static_cast<double>(k)) << "the j = 0 frame, captured at kT";
    EXPECT_EQ(p.y, -p.x);
    EXPECT_EQ(p.phi, 0.5 * p.x);
  }
  const auto& c = f.gateway.counters(0);
  EXPECT_EQ(c.published, 4u);
  EXPECT_EQ(c.frames[static_cast<std::size_t>(PoseFrameFate::candidate)], 4u);
  EXPECT_EQ(c.frames[static_cast<std::size_t>(PoseFrameFate::between_steps)], 4u * 19u);
}

TEST(SensorGatewayCore, OccludedOrMissingBoundaryFrameGivesNoSample) {
  Fixture f;
  f.stream(0, 0);
  f.stream(0, 1, -1, 0);  // the boundary frame is occluded
  f.stream(0, 2, 0);      // the boundary frame never arrives
  for (Step k = 0; k < 3; ++k) f.gateway.publish(k);
  ASSERT_EQ(f.published.size(), 1u) << "only step 0 has a sample";
  EXPECT_EQ(f.published[0].step, 0);
  const auto& c = f.gateway.counters(0);
  EXPECT_EQ(c.missing, 2u);
  EXPECT_EQ(c.frames[static_cast<std::size_t>(PoseFrameFate::occluded)], 1u);
  // abs2 sent nothing at all: missing every step.
  EXPECT_EQ(f.gateway.counters(1).missing, 3u);
}

TEST(SensorGatewayCore, NearestFrameWithinHalfACapturePeriodWins) {
  Fixture f;
  // Offsets that are powers of two, so every distance is exact.
  EXPECT_EQ(f.gateway.on_frame(frame(0, 1.0 + 0.00390625, 4.0)), PoseFrameFate::candidate);
  EXPECT_EQ(f.gateway.on_frame(frame(0, 1.0 - 0.001953125, 3.0)), PoseFrameFate::candidate)
      << "nearer to 5 T = 1 s";
  EXPECT_EQ(f.gateway.on_frame(frame(0, 1.0 + 0.001953125, 9.0)), PoseFrameFate::not_nearest)
      << "as near: the first received stays";
  EXPECT_EQ(f.gateway.on_frame(frame(0, 1.0 + 0.0051, 5.1)), PoseFrameFate::between_steps);
  EXPECT_EQ(f.gateway.on_frame(frame(0, 1.0 + 0.005, 5.0)), PoseFrameFate::not_nearest)
      << "exactly half a capture period away is still a candidate";
  for (Step k = 0; k <= 5; ++k) f.gateway.publish(k);
  ASSERT_EQ(f.published.size(), 1u);
  EXPECT_EQ(f.published[0].step, 5);
  EXPECT_EQ(f.published[0].x, 3.0);
}

TEST(SensorGatewayCore, LateEarlyAndUnknownFramesAreDroppedAndCounted) {
  Fixture f;
  f.stream(0, 0);
  f.gateway.publish(0);
  EXPECT_EQ(f.gateway.on_frame(frame(0, 0.0, 1.0)), PoseFrameFate::late);
  EXPECT_EQ(f.gateway.on_frame(frame(0, 8 * kT, 1.0)), PoseFrameFate::candidate);
  EXPECT_EQ(f.gateway.on_frame(frame(0, 9 * kT, 1.0)), PoseFrameFate::too_early);
  EXPECT_EQ(f.gateway.on_frame(frame(0, 1e300, 1.0)), PoseFrameFate::too_early);
  EXPECT_EQ(f.gateway.on_frame(frame(0, -1e300, 1.0)), PoseFrameFate::too_early);
  EXPECT_EQ(f.gateway.on_frame(frame(0, -3 * kT, 1.0)), PoseFrameFate::late);
  EXPECT_EQ(f.gateway.on_frame(frame(5, kT, 1.0)), PoseFrameFate::unknown_agent);
  // Skipped steps: publishing 8 directly still finds its frame.
  EXPECT_EQ(f.gateway.publish(8), 1u);
  EXPECT_EQ(f.published.back().step, 8);
  const auto& c = f.gateway.counters(0);
  EXPECT_EQ(c.frames[static_cast<std::size_t>(PoseFrameFate::late)], 2u);
  EXPECT_EQ(c.frames[static_cast<std::size_t>(PoseFrameFate::too_early)], 3u);
}

TEST(SensorGatewayCore, ConstructionErrors) {
  transport::InProcessBus bus;
  EXPECT_THROW(SensorGatewayCore({}, {}, bus), std::invalid_argument);
  EXPECT_THROW(SensorGatewayCore({{0, "a"}, {0, "b"}}, {}, bus), std::invalid_argument);
  EXPECT_THROW(SensorGatewayCore({{0, "a"}}, {kT, 0.0, 0, 8}, bus), std::invalid_argument);
  EXPECT_THROW(SensorGatewayCore({{0, "a"}}, {-kT, 100.0, 0, 8}, bus), std::invalid_argument);
  EXPECT_THROW(SensorGatewayCore({{0, "a"}}, {kT, 100.0, 0, 0}, bus), std::invalid_argument);
}

}  // namespace
}  // namespace smcpc::runtime
