#pragma once
// Private to smcpc_devices: a dense bounded-variable primal simplex for the
// allocator's tiny linear programs,
//
//     minimise cost^T x  subject to  A x = b,  0 <= x_j <= upper_j,
//
// with exactly three equality rows (f_xb, f_yb, f_T) and at most
// kMaxLpColumns columns. Two phases with one artificial variable per row;
// Bland's rule (smallest index enters, smallest index leaves on ties) so it
// cannot cycle and the answer depends on nothing but the input. All storage
// has a fixed size: no heap, re-entrant.

#include <array>

#include <Eigen/Core>

#include "smcpc/devices/thrusters.hpp"

namespace smcpc::devices::detail {

/// One column per thruster plus one for the scale factor of the saturation
/// problems.
inline constexpr int kMaxLpColumns = static_cast<int>(kMaxThrusters) + 1;

/// A phase-1 sum of |A x - b| up to this is "reachable" [N or N m]; wrenches
/// are of order 0.01 .. 10, so this is far below anything that matters and
/// far above rounding.
inline constexpr double kFeasibilityTolerance = 1e-10;

using LpMatrix = Eigen::Matrix<double, 3, kMaxLpColumns>;

struct BoundedLp {
  int columns = 0;  ///< used columns of A
  LpMatrix A = LpMatrix::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::array<double, kMaxLpColumns> upper{};  ///< finite, >= 0
  std::array<double, kMaxLpColumns> cost{};
};

enum class LpStatus { optimal, infeasible, iteration_limit };

struct LpSolution {
  LpStatus status = LpStatus::infeasible;
  std::array<double, kMaxLpColumns> x{};  ///< clamped into [0, upper]
  double residual = 0.0;                  ///< |A x - b|_1 of the returned x
};

LpSolution solve_bounded_lp(const BoundedLp& lp);

/// Largest alpha in [0, 1] such that A_M s = b + alpha v for some s in
/// [0, upper] (A_M, upper: the first `lp.columns` columns of `lp`; lp.b and
/// lp.cost are ignored). Returns the solution with x[lp.columns] = alpha, or
/// status infeasible when not even alpha = 0 is reachable.
LpSolution max_reachable_fraction(const BoundedLp& lp, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& v);

}  // namespace smcpc::devices::detail
