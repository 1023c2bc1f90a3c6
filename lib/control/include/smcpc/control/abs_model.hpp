#pragma once
// Discrete model of one air-bearing spacecraft simulator (section 3.3, eq. 1).
//
// State x = [d_x, d_y, phi, v_x, v_y, omega] ([m, m, rad, m/s, m/s, rad/s]),
// input u = [f_x, f_y, f_T] (inertial-frame force [N] and torque [N m]),
// output y = [d_x, d_y, phi]. A and B are the exact zero-order-hold
// discretisation of the double integrator (v_dot = f / m, omega_dot = f_T / J)
// with period T.

#include <Eigen/Core>

namespace smcpc::control {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix63 = Eigen::Matrix<double, 6, 3>;
using Matrix36 = Eigen::Matrix<double, 3, 6>;

struct AbsModel {
  double mass = 0.0;     ///< m [kg]
  double inertia = 0.0;  ///< J [kg m^2]
  double T = 0.0;        ///< sampling period [s]
  Matrix6 A;
  Matrix63 B;
  Matrix36 C;
  Matrix6 A_inv;  ///< A^-1, needed when tau = a + s = 0 (eq. 23 has A^(tau-1))
};

/// Builds A, B, C of section 3.3. Throws std::invalid_argument unless
/// mass, inertia and T are finite and positive.
AbsModel make_abs_model(double mass, double inertia, double T);

/// I_mJ = diag(m, m, J) (eq. 16).
Vector3 inertia_diagonal(const AbsModel& model);

}  // namespace smcpc::control
