#include "smcpc/control/observer_gain.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smcpc::control {

Matrix63 kalman_gain(const AbsModel& model, const Vector3& process_noise,
                     const Vector3& measurement_noise) {
  for (int i = 0; i < 3; ++i) {
    if (!(process_noise[i] > 0.0) || !(measurement_noise[i] > 0.0) ||
        !std::isfinite(process_noise[i]) || !std::isfinite(measurement_noise[i])) {
      throw std::invalid_argument("Kalman observer needs finite positive noise levels (axis " +
                                  std::to_string(i) + ")");
    }
  }
  const Matrix6 Q =
      model.B * process_noise.cwiseProduct(process_noise).asDiagonal() * model.B.transpose();
  const Matrix3 R = measurement_noise.cwiseProduct(measurement_noise).asDiagonal();
  const Matrix6& A = model.A;
  const Matrix36& C = model.C;
  // Prediction-form Riccati recursion P <- A P A' + Q - A P C' (C P C' + R)^-1 C P A'.
  Matrix6 P = Q + Matrix6::Identity();
  Matrix63 L = Matrix63::Zero();
  constexpr int kMaxIterations = 200000;
  for (int it = 0; it < kMaxIterations; ++it) {
    const Matrix3 S = C * P * C.transpose() + R;
    const Matrix63 L_next = A * P * C.transpose() * S.inverse();
    const Matrix6 P_next = A * P * A.transpose() + Q - L_next * S * L_next.transpose();
    // Relative to P itself: its entries are ~1e-6, so an absolute test would stop early.
    const double change = (P_next - P).norm() / P.norm();
    P = 0.5 * (P_next + P_next.transpose());
    L = L_next;
    if (change < 1e-14 && it > 10) {
      return L;
    }
  }
  throw std::runtime_error("Kalman gain: the Riccati iteration did not converge");
}

Matrix63 pole_placement_gain(const AbsModel& model, const std::array<double, 2>& poles) {
  for (double p : poles) {
    if (!std::isfinite(p) || p <= -1.0 || p >= 1.0) {
      throw std::invalid_argument("observer poles must lie in (-1, 1); got " + std::to_string(p));
    }
  }
  // Per axis A - L C = [[1 - l1, T], [-l2, 1]]: characteristic polynomial
  // z^2 - (2 - l1) z + (1 - l1 + T l2) = (z - p1)(z - p2).
  const double l1 = 2.0 - poles[0] - poles[1];
  const double l2 = (poles[0] * poles[1] - 1.0 + l1) / model.T;
  Matrix63 L = Matrix63::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    L(axis, axis) = l1;
    L(axis + 3, axis) = l2;
  }
  return L;
}

}  // namespace smcpc::control
