// The observer's memory: a measurement delivered late gives, once it is in,
// exactly (bit for bit) the estimate it would have given on time with the
// same inputs; one older than the memory, or one for a step that had its
// measurement, changes nothing.

#include "smcpc/control/observer_history.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "smcpc/control/controller.hpp"
#include "smcpc/control/observer_gain.hpp"
#include "smcpc/control/sliding_mode.hpp"

namespace smcpc::control {
namespace {

struct Sequence {
  std::vector<Vector3> y, u;
};

Sequence random_sequence(int steps, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-0.3, 0.3);
  Sequence s;
  for (int k = 0; k < steps; ++k) {
    s.y.emplace_back(d(rng), d(rng), d(rng));
    s.u.emplace_back(d(rng), d(rng), 0.1 * d(rng));
  }
  return s;
}

const AbsModel kModel = make_abs_model(19.4, 0.195, 0.2);

Matrix63 gain() {
  return kalman_gain(kModel, {0.02, 0.02, 0.002}, {0.001, 0.001, 0.002});
}

TEST(ObserverHistory, LateMeasurementsGiveTheOnTimeEstimateExactly) {
  const auto seq = random_sequence(40, 7);
  ObserverHistory on_time(kModel, gain(), 16);
  ObserverHistory late(kModel, gain(), 16);
  Vector6 x0 = Vector6::Zero();
  x0.head<3>() << 0.7, 2.0, 0.09;
  on_time.reset(x0);
  late.reset(x0);
  // Steps 10, 11 and 12 come 3, 1 and 5 steps late; 20 comes 15 late.
  const std::vector<std::pair<int, int>> delays{{10, 3}, {11, 1}, {12, 5}, {20, 15}};
  auto late_by = [&](int k) {
    for (auto [step, d] : delays)
      if (step == k) return d;
    return 0;
  };
  for (int k = 0; k < 40; ++k) {
    on_time.update(k, seq.y[static_cast<size_t>(k)], seq.u[static_cast<size_t>(k)]);
    // Deliveries due now, older steps first.
    for (int j = 0; j < k; ++j) {
      if (late_by(j) > 0 && j + late_by(j) == k) {
        EXPECT_TRUE(late.revise(j, seq.y[static_cast<size_t>(j)])) << "step " << j;
      }
    }
    if (late_by(k) > 0) {
      late.predict(k, seq.u[static_cast<size_t>(k)]);
    } else {
      late.update(k, seq.y[static_cast<size_t>(k)], seq.u[static_cast<size_t>(k)]);
    }
    const bool all_in = k >= 17 && k < 20;  // 12 arrived at 17, 20 not yet missing
    if (all_in || k >= 35) {
      EXPECT_EQ(late.state(), on_time.state()) << "step " << k;  // bit for bit
    } else if (k >= 10 && k < 17) {
      EXPECT_NE(late.state(), on_time.state()) << "step " << k;
    }
  }
}

TEST(ObserverHistory, TooOldOrAlreadyMeasuredChangesNothing) {
  const auto seq = random_sequence(30, 3);
  ObserverHistory obs(kModel, gain(), 4);
  obs.reset(Vector6::Zero());
  for (int k = 0; k < 30; ++k) {
    if (k == 10 || k == 20) {
      obs.predict(k, seq.u[static_cast<size_t>(k)]);
    } else {
      obs.update(k, seq.y[static_cast<size_t>(k)], seq.u[static_cast<size_t>(k)]);
    }
  }
  const Vector6 before = obs.state();
  EXPECT_FALSE(obs.revise(20, seq.y[20]));  // 10 steps back, memory 4
  EXPECT_FALSE(obs.revise(28, seq.y[28]));  // had its measurement
  EXPECT_FALSE(obs.revise(31, seq.y[0]));   // not run yet
  EXPECT_EQ(obs.state(), before);
  ObserverHistory none(kModel, gain(), 0);
  none.reset(Vector6::Zero());
  none.predict(0, seq.u[0]);
  EXPECT_FALSE(none.revise(0, seq.y[0]));
}

TEST(ObserverHistory, WithoutMeasurementTheObserverRunsOnItsModel) {
  ObserverHistory obs(kModel, gain(), 4);
  Vector6 x = Vector6::Zero();
  x << 0.1, 0.2, 0.3, 0.01, -0.02, 0.003;
  obs.reset(x);
  const Vector3 u(0.2, -0.1, 0.01);
  obs.predict(0, u);
  // Zero innovation: x+ = A x + B u (to rounding).
  const Vector6 model = kModel.A * x + kModel.B * u;
  EXPECT_LT((obs.state() - model).norm(), 1e-14);
}

// The controller's own memory: a pose missing at step 5 and delivered
// before step 6 gives the estimate of the controller that had it on time,
// since the inputs its observer uses up to then (U(k-s), tau = s + a = 2
// steps old) were computed before the two differed.
TEST(ObserverHistory, ControllerRevisionMatchesTheOnTimeController) {
  ControllerSpec spec;
  spec.model = kModel;
  spec.L = gain();
  spec.gains.q = {0.02, 0.02, 0.3};
  spec.gains.c = {0.15, 0.15, 0.2};
  spec.gains.eps = {0.005, 0.005, 0.01};
  for (int a = 0; a < 3; ++a) {
    spec.gains.zeta[a] = default_zeta(spec.gains.q[a], spec.gains.eps[a], 0.2);
  }
  spec.shape = {1, 1, 2, 3, 0};
  spec.reference = {ConstantRef{0.5}, ConstantRef{-0.2}, ConstantRef{0.1}};
  spec.cooperation = false;
  spec.observer_history = 8;
  AgentController on_time(spec);
  AgentController late(spec);
  const Vector3 y0(0.0, 0.0, 0.0);
  on_time.reset(y0);
  late.reset(y0);
  const auto seq = random_sequence(12, 11);
  for (long k = 0; k < 12; ++k) {
    const Vector3& y = seq.y[static_cast<size_t>(k)];
    static_cast<void>(on_time.step(k, y, {}));
    if (k == 5) {
      static_cast<void>(late.step_without_measurement(k, {}));
      EXPECT_NE(late.observer_state(), on_time.observer_state());
    } else {
      if (k == 6) {
        ASSERT_TRUE(late.revise_measurement(5, seq.y[5]));
        EXPECT_FALSE(late.revise_measurement(5, seq.y[5]));  // once
      }
      static_cast<void>(late.step(k, y, {}));
    }
    if (k == 6) {
      EXPECT_EQ(late.observer_state(), on_time.observer_state());
    }
  }
}

}  // namespace
}  // namespace smcpc::control
