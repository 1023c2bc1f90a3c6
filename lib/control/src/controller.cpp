#include "smcpc/control/controller.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smcpc::control {
namespace {

// I_(n) (x) diag(d): the per-block diagonal repeated n times.
VectorX repeat(const Vector3& d, int n) {
  VectorX r(3 * n);
  for (int b = 0; b < n; ++b) r.segment<3>(3 * b) = d;
  return r;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("controller: " + what);
}

}  // namespace

AgentController::AgentController(ControllerSpec spec) : spec_(std::move(spec)) {
  const auto& g = spec_.gains;
  const double T = spec_.model.T;
  for (int i = 0; i < 3; ++i) {
    require(g.q[i] > 0.0 && g.c[i] > 0.0 && g.eps[i] > 0.0 && g.zeta[i] > 0.0,
            "q, c, eps and zeta must be positive");
    require(1.0 - g.q[i] * T > 0.0, "1 - qT must be positive");
    require(spec_.W_self[i] > 0.0, "W_self must be positive (Gamma must be invertible)");
    for (const auto& n : spec_.neighbors) require(n.W[i] >= 0.0, "W_neighbor must be >= 0");
  }
  pred_ = build_stacked_predictor(spec_.model, spec_.L, g.c, spec_.shape);
  observer_ = ObserverHistory(spec_.model, spec_.L, spec_.observer_history);

  const PredictorShape& sh = spec_.shape;
  const int nu = sh.input_blocks();
  const VectorX mj = repeat(inertia_diagonal(spec_.model), nu);
  const VectorX sq = repeat(g.q, nu);
  const VectorX sc = repeat(g.c, nu);
  // Eq. 38: M = (I + I_mJ S_q H_S + I_mJ S_c H_V)^-1.
  const MatrixX M_inv =
      MatrixX::Identity(3 * nu, 3 * nu) +
      mj.asDiagonal() * (sq.asDiagonal() * pred_.H_S + sc.asDiagonal() * pred_.H_V);
  M_ = M_inv.inverse();
  M_neg_mj_ = -M_ * mj.asDiagonal();

  // Eq. 40 (corrected): Phi = I_C H_Y M; Gamma = sum_j Phi' W_j Phi + I (x) W_i.
  H_Y_own_ = pred_.H_Y.bottomRows(3 * sh.Ny);
  Phi_ = H_Y_own_ * M_;
  const MatrixX& Phi = Phi_;
  MatrixX Gamma = repeat(spec_.W_self, nu).asDiagonal();
  for (const auto& n : spec_.neighbors) {
    Gamma += Phi.transpose() * repeat(n.W, sh.Ny).asDiagonal() * Phi;
  }
  gamma_inv_ = Gamma.inverse();
  K_ = gamma_inv_ * Phi.transpose();
  coop_gain_ = M_ * K_;
  // Every set of silent neighbours, so that step() need not build one.
  const std::size_t n = spec_.neighbors.size();
  if (n <= kPrecomputedNeighbors) {
    silent_gains_.resize(std::size_t{1} << n);
    std::vector<bool> silent(n);
    for (std::size_t mask = 1; mask < silent_gains_.size(); ++mask) {
      for (std::size_t j = 0; j < n; ++j) silent[j] = ((mask >> j) & 1U) != 0;
      silent_gains_[mask] = make_gains(silent);
    }
  }

  u_past_ = VectorX::Zero(3 * sh.tau());
  b_s_ = VectorX::Zero(3 * nu);
  b_v_ = VectorX::Zero(3 * nu);
  b_y_ = VectorX::Zero(3 * sh.output_blocks());
  w_ = VectorX::Zero(3 * nu);
  gamma_ = VectorX::Zero(3 * nu);
  u_hat_ = VectorX::Zero(3 * nu);
  c_hat_ = VectorX::Zero(3 * nu);
  y_pred_ = VectorX::Zero(3 * sh.output_blocks());
  y_own_ = VectorX::Zero(3 * sh.Ny);
  e_own_ = VectorX::Zero(3 * sh.Ny);
  acc_ = VectorX::Zero(3 * sh.Ny);
  s_d_ = VectorX::Zero(3 * nu);
  v_d_ = VectorX::Zero(3 * nu);
  a_d_ = VectorX::Zero(3 * nu);
}

void AgentController::reset(const Vector3& y0) {
  Vector6 x0 = Vector6::Zero();
  x0.head<3>() = y0;
  observer_.reset(x0);
  u_past_.setZero();
  u_hat_.setZero();
  c_hat_.setZero();
  y_pred_.setZero();
  last_k_ = 0;
}

void AgentController::set_state(const Vector6& x_hat, const VectorX& u_past) {
  require(u_past.size() == u_past_.size(), "set_state: U(k-s) has the wrong size");
  observer_.set_state(x_hat);
  u_past_ = u_past;
}

double AgentController::saturate(double s, int axis) const {
  const double zeta = spec_.gains.zeta[axis];
  switch (sat_mode_) {
    case SatMode::linear_inside_band:
      return s / zeta;
    case SatMode::constant_outside_band:
      return 0.0;  // the constant +/-1 is an offset; its linear part is zero
    case SatMode::nominal:
      break;
  }
  return sat(s, zeta);
}

// The predictive sliding-mode law without cooperation: U-hat = gamma.
void AgentController::sliding_mode_law(long k, const Vector3& y) {
  const PredictorShape& sh = spec_.shape;
  const auto& g = spec_.gains;
  const double T = spec_.model.T;
  const int nu = sh.input_blocks();

  // Predicted sliding variables, velocities and outputs without U-hat
  // (eqs 30, 33, 35: the E, F, G terms).
  b_s_.noalias() = pred_.E_S * observer_.state();
  b_s_.noalias() += pred_.F_S * y;
  b_s_.noalias() += pred_.G_S * u_past_;
  b_v_.noalias() = pred_.E_V * observer_.state();
  b_v_.noalias() += pred_.F_V * y;
  b_v_.noalias() += pred_.G_V * u_past_;
  b_y_.noalias() = pred_.E_Y * observer_.state();
  b_y_.noalias() += pred_.F_Y * y;
  b_y_.noalias() += pred_.G_Y * u_past_;

  // Desired values over k+a ... k+a+N_u, newest first: V_d, V-dot_d and
  // S_d = S_c Y_d + V_d (eq. 36).
  for (int b = 0; b < nu; ++b) {
    const double t = static_cast<double>(k + sh.a + (sh.Nu - b)) * T;
    for (int axis = 0; axis < 3; ++axis) {
      const RefPoint r = evaluate(spec_.reference[static_cast<size_t>(axis)], t);
      const int i = 3 * b + axis;
      v_d_[i] = r.rate;
      a_d_[i] = r.acceleration;
      s_d_[i] = g.c[axis] * r.value + r.rate;
    }
  }

  // Eq. 38: gamma = -M I_mJ w, with
  //   w = S_c (V-hat - V_d) - V-dot_d + S_eps S_gn sat(s-hat(k+a) - s_d(k+a)) + S_q (S-hat - S_d)
  // evaluated without the U-hat terms (those are folded into M).
  for (int axis = 0; axis < 3; ++axis) {
    const int last = 3 * sh.Nu + axis;  // block of time k+a
    const double sigma = saturate(b_s_[last] - s_d_[last], axis);
    for (int b = 0; b < nu; ++b) {
      const int i = 3 * b + axis;
      const double sign = ((sh.Nu - b) % 2 == 0) ? 1.0 : -1.0;  // S_gn: (-1)^p for time k+a+p
      w_[i] = g.c[axis] * (b_v_[i] - v_d_[i]) - a_d_[i] + g.eps[axis] * sign * sigma +
              g.q[axis] * (b_s_[i] - s_d_[i]);
    }
  }
  gamma_.noalias() = M_neg_mj_ * w_;
  u_hat_ = gamma_;
  c_hat_.setZero();
}

// Adds M C-hat to U-hat (eqs 37-40) when every neighbour's rows are in.
StepStatus AgentController::cooperate(long k, std::span<const NeighborPrediction> nbr) {
  const PredictorShape& sh = spec_.shape;
  const double T = spec_.model.T;
  StepStatus status = StepStatus::ok;
  if (spec_.cooperation && !spec_.neighbors.empty()) {
    bool all_present = nbr.size() == spec_.neighbors.size();
    bool any_silent = false;
    silent_.assign(nbr.size(), false);
    for (size_t j = 0; all_present && j < nbr.size(); ++j) {
      all_present = nbr[j].present || nbr[j].silent;
      silent_[j] = nbr[j].silent;
      any_silent = any_silent || nbr[j].silent;
    }
    const bool all_silent =
        std::all_of(nbr.begin(), nbr.end(), [](const NeighborPrediction& p) { return p.silent; });
    if (!all_present) {
      status = StepStatus::cooperation_waiting;
    } else if (!all_silent) {
      // Own predicted tracking error over k+a+1 ... k+a+N_y with U-hat = gamma:
      // I_C (E x + F y + G U + H_Y gamma) - Y_di.
      y_own_ = b_y_.tail(3 * sh.Ny);
      y_own_.noalias() += H_Y_own_ * gamma_;
      for (int b = 0; b < sh.Ny; ++b) {
        const double t = static_cast<double>(k + sh.a + (sh.Ny - b)) * T;
        for (int axis = 0; axis < 3; ++axis) {
          const int i = 3 * b + axis;
          e_own_[i] = y_own_[i] - evaluate(spec_.reference[static_cast<size_t>(axis)], t).value;
        }
      }
      // sum_j (I (x) W_ij) ((Y_j - Y_dj) - (Y_i - Y_di)), rows looked up by step.
      acc_.setZero();
      for (size_t j = 0; j < nbr.size() && status == StepStatus::ok; ++j) {
        const NeighborPrediction& p = nbr[j];
        if (p.silent) continue;  // W_ij = 0
        const NeighborSpec& ns = spec_.neighbors[j];
        for (int b = 0; b < sh.Ny; ++b) {
          const long step_of_row = k + sh.a + (sh.Ny - b);
          const long row = step_of_row - p.first_step;
          if (row < 0 || row >= p.rows || p.data == nullptr) {
            status = StepStatus::neighbor_rows_missing;
            break;
          }
          const double t = static_cast<double>(step_of_row) * T;
          for (int axis = 0; axis < 3; ++axis) {
            const int i = 3 * b + axis;
            const double e_j =
                p.data[3 * row + axis] - evaluate(ns.reference[static_cast<size_t>(axis)], t).value;
            acc_[i] += ns.W[axis] * (e_j - e_own_[i]);
          }
        }
      }
      if (status == StepStatus::ok && !any_silent) {
        c_hat_.noalias() = K_ * acc_;           // eq. 40
        u_hat_.noalias() += coop_gain_ * acc_;  // eq. 37: U-hat = gamma + M C-hat
      } else if (status == StepStatus::ok) {
        const CoopGains& without = gains_without(silent_);
        c_hat_.noalias() = without.K * acc_;
        u_hat_.noalias() += without.coop_gain * acc_;
      }
    }
  }
  return status;
}

StepStatus AgentController::step(long k, const Vector3& y,
                                 std::span<const NeighborPrediction> nbr) {
  return run(k, y, true, nbr);
}

StepStatus AgentController::step_without_measurement(long k,
                                                     std::span<const NeighborPrediction> nbr) {
  const Vector3 y = spec_.model.C * observer_.state();
  return run(k, y, false, nbr);
}

bool AgentController::revise_measurement(long k, const Vector3& y) {
  return observer_.revise(k, y);
}

StepStatus AgentController::run(long k, const Vector3& y, bool measured,
                                std::span<const NeighborPrediction> nbr) {
  last_k_ = k;
  sliding_mode_law(k, y);
  const StepStatus status = cooperate(k, nbr);

  if (spec_.saturation) apply_force_box(k, y);

  // What the neighbours receive: outputs predicted with the final U-hat.
  y_pred_ = b_y_;
  y_pred_.noalias() += pred_.H_Y * u_hat_;

  // Observer update (eq. 21) with u(k-s), then shift U(k-s) by one step.
  const int tau = spec_.shape.tau();
  const Vector3 u_new = u_hat_.tail<3>();
  const Vector3 u_oldest = tau > 0 ? Vector3(u_past_.tail<3>()) : u_new;
  if (measured) {
    observer_.update(k, y, u_oldest);
  } else {
    observer_.predict(k, u_oldest);
  }
  for (int b = tau - 1; b > 0; --b) u_past_.segment<3>(3 * b) = u_past_.segment<3>(3 * (b - 1));
  if (tau > 0) u_past_.head<3>() = u_new;
  return status;
}

const AgentController::CoopGains& AgentController::gains_without(const std::vector<bool>& silent) {
  if (!silent_gains_.empty()) {
    std::size_t mask = 0;
    for (std::size_t j = 0; j < silent.size(); ++j) mask |= silent[j] ? std::size_t{1} << j : 0;
    return silent_gains_[mask];
  }
  for (const auto& [key, gains] : dropped_gains_) {
    if (key == silent) return gains;
  }
  dropped_gains_.emplace_back(silent, make_gains(silent));
  return dropped_gains_.back().second;
}

AgentController::CoopGains AgentController::make_gains(const std::vector<bool>& silent) const {
  // Eq. 40's Gamma over the neighbours still in: W_ij = 0 for the others.
  const PredictorShape& sh = spec_.shape;
  MatrixX Gamma = repeat(spec_.W_self, sh.input_blocks()).asDiagonal();
  for (std::size_t j = 0; j < spec_.neighbors.size(); ++j) {
    if (j < silent.size() && silent[j]) continue;
    Gamma += Phi_.transpose() * repeat(spec_.neighbors[j].W, sh.Ny).asDiagonal() * Phi_;
  }
  CoopGains g;
  g.K = Gamma.inverse() * Phi_.transpose();
  g.coop_gain = M_ * g.K;
  return g;
}

void AgentController::apply_force_box(long /*k*/, const Vector3& y) {
  // Rotate every element into the body frame with the predicted attitude
  // phi-hat(k+a|k-s) (R_b^i, eqs 2-3), clamp each component to the box, and
  // rotate back. One attitude for the whole sequence keeps this cheap; the
  // attitude moves by well under a degree over a horizon.
  const double phi = pred_.E_X.row(2).dot(observer_.state().transpose()) +
                     pred_.F_X.row(2).dot(y.transpose()) +
                     (pred_.G_X.cols() > 0 ? pred_.G_X.row(2).dot(u_past_.transpose()) : 0.0);
  const double cs = std::cos(phi);
  const double sn = std::sin(phi);
  for (int b = 0; b < spec_.shape.input_blocks(); ++b) {
    auto u = u_hat_.segment<3>(3 * b);
    // body = R^T inertial, with R = [[cos, -sin], [sin, cos]].
    double fxb = cs * u[0] + sn * u[1];
    double fyb = -sn * u[0] + cs * u[1];
    fxb = std::clamp(fxb, -spec_.box.fx, spec_.box.fx);
    fyb = std::clamp(fyb, -spec_.box.fy, spec_.box.fy);
    u[0] = cs * fxb - sn * fyb;
    u[1] = sn * fxb + cs * fyb;
    u[2] = std::clamp(u[2], -spec_.box.torque, spec_.box.torque);
  }
}

}  // namespace smcpc::control
