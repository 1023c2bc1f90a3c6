#include "smcpc/control/predictor.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace smcpc::control {

Matrix6 model_power(const AbsModel& model, int n) {
  if (n < -1) {
    throw std::invalid_argument("model_power: exponent " + std::to_string(n) + " < -1");
  }
  if (n == -1) return model.A_inv;
  Matrix6 r = Matrix6::Identity();
  for (int i = 0; i < n; ++i) r = r * model.A;
  return r;
}

namespace {

// The blocks of one family (output map P = C, S_s or V), rows newest first.
struct Family {
  MatrixX E, F, G, H;
};

// Rows for times k+a+t, t = top ... bottom (descending). Each row of the
// family is P x-hat(k+a+t|k-s) with, from eqs 23, 25, 28,
//   x-hat(k+a+t) = A^(t+tau-1) [(A - LC) x-hat + L y]
//                + sum_r A^(t+r) B u(k+a-1-r)                (r = 0 .. tau-1)
//                + sum_{p<min(t,Nu)} A^(t-1-p) B u-hat(k+a+p)
//                + [t > Nu] sum_{q=0}^{t-1-Nu} A^q B u-hat(k+a+Nu)   (held input).
Family build_family(const AbsModel& model, const Matrix63& L, const PredictorShape& sh,
                    const Eigen::Matrix<double, Eigen::Dynamic, 6>& P, int top, int bottom) {
  const int tau = sh.tau();
  const int rows_per = static_cast<int>(P.rows());
  const int blocks = top - bottom + 1;
  Family f;
  f.E = MatrixX::Zero(rows_per * blocks, 6);
  f.F = MatrixX::Zero(rows_per * blocks, 3);
  f.G = MatrixX::Zero(rows_per * blocks, 3 * tau);
  f.H = MatrixX::Zero(rows_per * blocks, 3 * sh.input_blocks());
  const Matrix6 A_minus_LC = model.A - L * model.C;
  for (int b = 0; b < blocks; ++b) {
    const int t = top - b;
    const int row = b * rows_per;
    const Matrix6 At = model_power(model, t + tau - 1);
    f.E.middleRows(row, rows_per) = P * At * A_minus_LC;
    f.F.middleRows(row, rows_per) = P * At * L;
    for (int r = 0; r < tau; ++r) {
      f.G.block(row, 3 * r, rows_per, 3) = P * model_power(model, t + r) * model.B;
    }
    // Column block of u-hat(k+a+p) sits at index N_u - p (newest first).
    for (int p = 0; p < sh.Nu && p < t; ++p) {
      f.H.block(row, 3 * (sh.Nu - p), rows_per, 3) = P * model_power(model, t - 1 - p) * model.B;
    }
    if (t > sh.Nu) {
      Matrix6 held = Matrix6::Zero();
      for (int q = 0; q <= t - 1 - sh.Nu; ++q) held += model_power(model, q);
      f.H.block(row, 0, rows_per, 3) = P * held * model.B;
    }
  }
  return f;
}

}  // namespace

StackedPredictor build_stacked_predictor(const AbsModel& model, const Matrix63& L,
                                         const Vector3& surface_slope, PredictorShape shape) {
  if (shape.a < 0 || shape.s < 0 || shape.Nu < 0 || shape.Ny < 1 || shape.cbar < 0) {
    throw std::invalid_argument("predictor shape needs a, s, N_u, cbar >= 0 and N_y >= 1");
  }
  Eigen::Matrix<double, 3, 6> S_s = Eigen::Matrix<double, 3, 6>::Zero();
  S_s.leftCols<3>() = surface_slope.asDiagonal();
  S_s.rightCols<3>().setIdentity();
  Eigen::Matrix<double, 3, 6> V = Eigen::Matrix<double, 3, 6>::Zero();
  V.rightCols<3>().setIdentity();

  StackedPredictor sp;
  sp.shape = shape;
  const Family y = build_family(model, L, shape, model.C, shape.output_blocks(), 1);
  const Family s = build_family(model, L, shape, S_s, shape.Nu, 0);
  const Family v = build_family(model, L, shape, V, shape.Nu, 0);
  const Family x = build_family(model, L, shape, Matrix6::Identity(), 0, 0);
  sp.E_Y = y.E, sp.F_Y = y.F, sp.G_Y = y.G, sp.H_Y = y.H;
  sp.E_S = s.E, sp.F_S = s.F, sp.G_S = s.G, sp.H_S = s.H;
  sp.E_V = v.E, sp.F_V = v.F, sp.G_V = v.G, sp.H_V = v.H;
  sp.E_X = x.E, sp.F_X = x.F, sp.G_X = x.G;
  return sp;
}

std::vector<Vector6> recursive_prediction(const AbsModel& model, const Matrix63& L,
                                          const PredictorShape& sh, const Vector6& x_prev,
                                          const Vector3& y, const VectorX& u_past,
                                          const VectorX& u_hat) {
  const int tau = sh.tau();
  if (u_past.size() != 3 * tau || u_hat.size() != 3 * sh.input_blocks()) {
    throw std::invalid_argument("recursive_prediction: input sizes do not match the shape");
  }
  // Newest-first stacks: u(k-s+l-1), l = 1..tau, is block tau - l of U(k-s).
  auto past = [&](int l) { return u_past.segment<3>(3 * (tau - l)); };
  // u-hat(k+a+p) is block N_u - p of U-hat; beyond N_u it holds (eq. 26).
  auto future = [&](int p) { return u_hat.segment<3>(3 * (sh.Nu - std::min(p, sh.Nu))); };

  // Eq. 21 without the input term: z = (A - LC) x-hat + L y.
  const Vector6 z = (model.A - L * model.C) * x_prev + L * y;
  Vector6 x;
  if (tau == 0) {
    x = model.A_inv * z;  // x-hat(k|k)
  } else {
    x = z + model.B * past(1);                                           // eq. 21: x-hat(k-s+1|k-s)
    for (int l = 2; l <= tau; ++l) x = model.A * x + model.B * past(l);  // eq. 22
  }
  std::vector<Vector6> out;
  const int horizon = std::max(sh.output_blocks(), sh.Nu);
  out.reserve(static_cast<size_t>(horizon) + 1);
  out.push_back(x);  // x-hat(k+a|k-s)
  for (int p = 1; p <= horizon; ++p) {
    x = model.A * x + model.B * future(p - 1);  // eqs 24, 27
    out.push_back(x);
  }
  return out;
}

}  // namespace smcpc::control
