// Model, observer gains and references.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "smcpc/control/abs_model.hpp"
#include "smcpc/control/observer_gain.hpp"
#include "smcpc/control/reference.hpp"

namespace smcpc::control {
namespace {

TEST(AbsModel, IsTheExactDiscretisationOfTheDoubleIntegrator) {
  const AbsModel m = make_abs_model(19.5, 0.198, 0.2);
  // Constant force over one period: x = v0 T + f T^2 / (2 m), v = v0 + f T / m.
  Vector6 x0;
  x0 << 1.0, 2.0, 0.1, 0.3, -0.2, 0.05;
  const Vector3 u(0.4, -0.1, 0.02);
  const Vector6 x1 = m.A * x0 + m.B * u;
  const double T = 0.2;
  EXPECT_NEAR(x1[0], 1.0 + 0.3 * T + 0.4 * T * T / (2 * 19.5), 1e-15);
  EXPECT_NEAR(x1[2], 0.1 + 0.05 * T + 0.02 * T * T / (2 * 0.198), 1e-15);
  EXPECT_NEAR(x1[4], -0.2 - 0.1 * T / 19.5, 1e-15);
  EXPECT_NEAR((m.A * m.A_inv - Matrix6::Identity()).norm(), 0.0, 1e-15);
  EXPECT_THROW(make_abs_model(0.0, 0.198, 0.2), std::invalid_argument);
  EXPECT_THROW(make_abs_model(19.5, std::nan(""), 0.2), std::invalid_argument);
}

TEST(ObserverGain, KalmanGainSolvesTheRiccatiEquationAndIsStable) {
  const AbsModel m = make_abs_model(19.4, 0.195, 0.2);
  const Vector3 qn(0.02, 0.02, 0.002), rn(0.001, 0.001, 0.002);
  const Matrix63 L = kalman_gain(m, qn, rn);
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Matrix6>(m.A - L * m.C).eigenvalues();
  EXPECT_LT(ev.cwiseAbs().maxCoeff(), 1.0);
  // L is the gain of a fixed point P of the Riccati map: recompute P from L.
  // For the predictor form, P = (A - L C) P (A - L C)' + Q + L R L'; iterate it.
  const Matrix6 Q = m.B * qn.cwiseProduct(qn).asDiagonal() * m.B.transpose();
  const Matrix3 R = rn.cwiseProduct(rn).asDiagonal();
  const Matrix6 F = m.A - L * m.C;
  Matrix6 P = Matrix6::Zero();
  for (int i = 0; i < 20000; ++i) P = F * P * F.transpose() + Q + L * R * L.transpose();
  const Matrix63 L_again = m.A * P * m.C.transpose() * (m.C * P * m.C.transpose() + R).inverse();
  EXPECT_LT((L_again - L).norm() / L.norm(), 1e-8);
  EXPECT_THROW(kalman_gain(m, Vector3(0.0, 1.0, 1.0), rn), std::invalid_argument);
}

TEST(ObserverGain, PolePlacementPutsThePolesWhereAsked) {
  const AbsModel m = make_abs_model(19.4, 0.195, 0.2);
  const Matrix63 L = pole_placement_gain(m, {0.25, 0.6});
  Eigen::VectorXd ev = Eigen::EigenSolver<Matrix6>(m.A - L * m.C).eigenvalues().real();
  std::sort(ev.data(), ev.data() + ev.size());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ev[i], 0.25, 1e-7);
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(ev[i], 0.6, 1e-7);
  EXPECT_THROW(pole_placement_gain(m, {1.0, 0.5}), std::invalid_argument);
}

TEST(Reference, DerivativesMatchFiniteDifferences) {
  const AxisReference refs[] = {ConstantRef{1.5}, RampRef{0.8, -0.007, 430.0},
                                StepRef{0.0, 1.0, 2.0}, SineRef{0.2, 0.7, 13.0, 0.4}};
  const double h = 1e-5;
  for (const auto& r : refs) {
    for (double t : {0.3, 1.1, 7.7, 100.0}) {
      const RefPoint p = evaluate(r, t);
      EXPECT_NEAR(p.rate, (evaluate(r, t + h).value - evaluate(r, t - h).value) / (2 * h), 1e-7);
      EXPECT_NEAR(p.acceleration, (evaluate(r, t + h).rate - evaluate(r, t - h).rate) / (2 * h),
                  1e-6);
    }
  }
}

TEST(Reference, CornersAreTakenFromTheRight) {
  const RampRef ramp{0.8, -0.007, 430.0};
  EXPECT_DOUBLE_EQ(evaluate(ramp, 430.0).value, 0.8 - 0.007 * 430.0);
  EXPECT_EQ(evaluate(ramp, 430.0).rate, 0.0);
  EXPECT_EQ(evaluate(ramp, 429.8).rate, -0.007);
  EXPECT_EQ(evaluate(StepRef{0.0, 1.0, 2.0}, 2.0).value, 1.0);
  EXPECT_EQ(evaluate(StepRef{0.0, 1.0, 2.0}, 1.999).value, 0.0);
}

}  // namespace
}  // namespace smcpc::control
