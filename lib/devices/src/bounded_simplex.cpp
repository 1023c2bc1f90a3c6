#include "bounded_simplex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace smcpc::devices::detail {
namespace {

constexpr int kRows = 3;
constexpr int kMaxVariables = kMaxLpColumns + kRows;  // structural + artificial
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A reduced cost must be at least this negative to improve: costs are of
// order 1 (valve openings), so this only filters rounding.
constexpr double kCostTolerance = 1e-11;
// Smallest |B^-1 a_j| entry accepted as a pivot; wrench entries are >= ~1e-3,
// so a smaller one is rounding noise and would blow the basis up.
constexpr double kPivotTolerance = 1e-9;
// Bland's rule terminates in finitely many pivots; the cap only guards
// against rounding pathologies (a few tens of pivots is typical).
constexpr int kMaxIterations = 2000;

class Simplex {
 public:
  explicit Simplex(const BoundedLp& lp) : lp_(lp), n_(lp.columns), total_(lp.columns + kRows) {
    for (int j = 0; j < n_; ++j) upper_[j] = lp.upper[j];
    // Start from x_structural = 0 with the artificials basic at |b_k|; each
    // artificial column carries the sign of its row so that it is >= 0.
    for (int k = 0; k < kRows; ++k) {
      sign_[k] = lp.b[k] < 0.0 ? -1.0 : 1.0;
      const int a = n_ + k;
      upper_[a] = kInfinity;
      basic_[k] = a;
      is_basic_[a] = true;
      x_[a] = std::abs(lp.b[k]);
    }
  }

  LpStatus run(const std::array<double, kMaxVariables>& cost) {
    for (int iter = 0; iter < kMaxIterations; ++iter) {
      refresh_basis();
      // Duals y = B^-T c_B, then the first improving nonbasic (Bland).
      Eigen::Vector3d c_b;
      for (int r = 0; r < kRows; ++r) c_b[r] = cost[basic_[r]];
      const Eigen::Vector3d y = b_inv_.transpose() * c_b;
      int entering = -1;
      double direction = 0.0;
      for (int j = 0; j < total_; ++j) {
        if (is_basic_[j] || upper_[j] <= 0.0) continue;  // basic or fixed at 0
        const double d = cost[j] - y.dot(column(j));
        if (!at_upper_[j] && d < -kCostTolerance) {
          entering = j;
          direction = 1.0;
          break;
        }
        if (at_upper_[j] && d > kCostTolerance) {
          entering = j;
          direction = -1.0;
          break;
        }
      }
      if (entering < 0) return LpStatus::optimal;
      if (!pivot(entering, direction)) return LpStatus::iteration_limit;  // unbounded: no such LP
    }
    return LpStatus::iteration_limit;
  }

  double artificial_sum() const {
    double s = 0.0;
    for (int k = 0; k < kRows; ++k) s += x_[n_ + k];
    return s;
  }

  // After phase 1: swap basic artificials for structural columns with a
  // zero-length (degenerate) pivot, then pin every artificial to [0, 0].
  void retire_artificials() {
    for (int r = 0; r < kRows; ++r) {
      if (basic_[r] < n_) continue;
      refresh_basis();
      const Eigen::RowVector3d row = b_inv_.row(r);
      for (int j = 0; j < n_; ++j) {
        if (is_basic_[j] || std::abs(row.dot(column(j))) <= kPivotTolerance) continue;
        const int leaving = basic_[r];
        is_basic_[leaving] = false;
        at_upper_[leaving] = false;
        x_[leaving] = 0.0;
        is_basic_[j] = true;
        basic_[r] = j;
        break;
      }
    }
    for (int k = 0; k < kRows; ++k) upper_[n_ + k] = 0.0;
    refresh_basis();
  }

  LpSolution solution(LpStatus status) {
    refresh_basis();
    LpSolution out;
    out.status = status;
    Eigen::Vector3d r = -lp_.b;
    for (int j = 0; j < n_; ++j) {
      out.x[j] = std::clamp(x_[j], 0.0, lp_.upper[j]);
      r += lp_.A.col(j) * out.x[j];
    }
    out.residual = r.lpNorm<1>();
    return out;
  }

 private:
  Eigen::Vector3d column(int j) const {
    if (j < n_) return lp_.A.col(j);
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[j - n_] = sign_[j - n_];
    return e;
  }

  // Recomputes B^-1 and the basic values from scratch every iteration: with
  // three rows this costs nothing and no rounding accumulates.
  void refresh_basis() {
    Eigen::Matrix3d b;
    for (int r = 0; r < kRows; ++r) b.col(r) = column(basic_[r]);
    b_inv_ = b.partialPivLu().inverse();
    Eigen::Vector3d rhs = lp_.b;
    for (int j = 0; j < total_; ++j) {
      if (!is_basic_[j] && x_[j] != 0.0) rhs -= column(j) * x_[j];
    }
    const Eigen::Vector3d x_b = b_inv_ * rhs;
    for (int r = 0; r < kRows; ++r) x_[basic_[r]] = x_b[r];
  }

  // Moves x_entering by direction * t, t from the ratio test; returns false
  // if nothing limits t (cannot happen: all structurals are bounded and the
  // phase-1 objective is bounded below).
  bool pivot(int entering, double direction) {
    const Eigen::Vector3d w = b_inv_ * column(entering);
    double t = upper_[entering];  // a bound flip of the entering variable
    int leave_row = -1;
    bool leave_to_upper = false;
    for (int r = 0; r < kRows; ++r) {
      const int i = basic_[r];
      const double dx = -direction * w[r];  // change of x_i per unit t
      double ti = kInfinity;
      bool to_upper = false;
      if (dx < -kPivotTolerance) {
        ti = std::max(0.0, x_[i]) / -dx;
      } else if (dx > kPivotTolerance && upper_[i] < kInfinity) {
        ti = std::max(0.0, upper_[i] - x_[i]) / dx;
        to_upper = true;
      } else {
        continue;
      }
      const bool better = ti < t || (ti == t && leave_row >= 0 && i < basic_[leave_row]);
      if (better) {
        t = ti;
        leave_row = r;
        leave_to_upper = to_upper;
      }
    }
    if (!(t < kInfinity)) return false;
    if (leave_row < 0) {
      at_upper_[entering] = direction > 0.0;
      x_[entering] = at_upper_[entering] ? upper_[entering] : 0.0;
      return true;
    }
    x_[entering] += direction * t;
    const int leaving = basic_[leave_row];
    is_basic_[leaving] = false;
    at_upper_[leaving] = leave_to_upper;
    x_[leaving] = leave_to_upper ? upper_[leaving] : 0.0;
    is_basic_[entering] = true;
    at_upper_[entering] = false;
    basic_[leave_row] = entering;
    return true;
  }

  const BoundedLp& lp_;
  int n_;
  int total_;
  std::array<double, kMaxVariables> x_{};
  std::array<double, kMaxVariables> upper_{};
  std::array<bool, kMaxVariables> is_basic_{};
  std::array<bool, kMaxVariables> at_upper_{};
  std::array<int, kRows> basic_{};
  std::array<double, kRows> sign_{};
  Eigen::Matrix3d b_inv_ = Eigen::Matrix3d::Identity();
};

}  // namespace

LpSolution solve_bounded_lp(const BoundedLp& lp) {
  Simplex simplex(lp);
  std::array<double, kMaxVariables> cost{};
  for (int k = 0; k < kRows; ++k) cost[lp.columns + k] = 1.0;  // phase 1: sum of artificials
  const LpStatus phase1 = simplex.run(cost);
  if (phase1 != LpStatus::optimal) return simplex.solution(phase1);
  if (simplex.artificial_sum() > kFeasibilityTolerance) {
    return simplex.solution(LpStatus::infeasible);
  }
  simplex.retire_artificials();
  cost.fill(0.0);
  for (int j = 0; j < lp.columns; ++j) cost[j] = lp.cost[j];
  return simplex.solution(simplex.run(cost));
}

LpSolution max_reachable_fraction(const BoundedLp& lp, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& v) {
  // A_M s - alpha v = b, alpha in [0, 1], maximise alpha.
  BoundedLp scaled = lp;
  const int a = lp.columns;
  scaled.columns = a + 1;
  scaled.A.col(a) = -v;
  scaled.b = b;
  scaled.upper[a] = 1.0;
  for (int j = 0; j < a; ++j) scaled.cost[j] = 0.0;
  scaled.cost[a] = -1.0;
  return solve_bounded_lp(scaled);
}

}  // namespace smcpc::devices::detail
