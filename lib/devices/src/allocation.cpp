#include "smcpc/devices/allocation.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "bounded_simplex.hpp"

namespace smcpc::devices {
namespace {

// The LP skeleton shared by all of an allocator's problems: columns of M,
// openings bounded by 1, cost 1 per opening (valve time).
detail::BoundedLp valve_time_lp(const WrenchMatrix& m) {
  detail::BoundedLp lp;
  lp.columns = static_cast<int>(m.cols());
  for (int j = 0; j < lp.columns; ++j) {
    lp.A.col(j) = m.col(j);
    lp.upper[static_cast<std::size_t>(j)] = 1.0;
    lp.cost[static_cast<std::size_t>(j)] = 1.0;
  }
  return lp;
}

bool feasible(const detail::LpSolution& s) {
  return s.status == detail::LpStatus::optimal &&
         s.residual <= detail::kFeasibilityTolerance * 10.0;
}

}  // namespace

WrenchMatrix wrench_matrix(const ThrusterLayout& layout) {
  WrenchMatrix m(3, static_cast<Eigen::Index>(layout.thrusters.size()));
  for (std::size_t i = 0; i < layout.thrusters.size(); ++i) {
    m.col(static_cast<Eigen::Index>(i)) = thruster_wrench(layout.thrusters[i]);
  }
  return m;
}

Allocator::Allocator(ThrusterLayout layout) : layout_(std::move(layout)) {
  validate_layout(layout_);
  matrix_ = wrench_matrix(layout_);
}

AllocationResult Allocator::allocate(const Eigen::Vector3d& inertial_wrench, double phi) const {
  AllocationResult out;
  allocate(inertial_wrench, phi, out);
  return out;
}

void Allocator::allocate(const Eigen::Vector3d& inertial_wrench, double phi,
                         AllocationResult& out) const {
  if (!inertial_wrench.allFinite() || !std::isfinite(phi)) {
    out.valve_force.assign(layout_.thrusters.size(), 0.0);
    out.requested_body = inertial_wrench;
    out.achieved_body.setZero();
    out.achieved_inertial.setZero();
    out.torque_fraction = 0.0;
    out.force_fraction = 0.0;
    out.valve_time = 0.0;
    out.saturated = true;
    out.status = AllocationStatus::non_finite_input;
    return;
  }
  allocate_body(body_from_inertial(inertial_wrench, phi), out);
  out.achieved_inertial = inertial_from_body(out.achieved_body, phi);
}

void Allocator::allocate_body(const Eigen::Vector3d& body_wrench, AllocationResult& out) const {
  const std::size_t n = layout_.thrusters.size();
  out.valve_force.resize(n);
  out.requested_body = body_wrench;
  const auto close_all = [&](AllocationStatus status) {
    std::fill(out.valve_force.begin(), out.valve_force.end(), 0.0);
    out.achieved_body.setZero();
    out.achieved_inertial.setZero();
    out.torque_fraction = 0.0;
    out.force_fraction = 0.0;
    out.valve_time = 0.0;
    out.saturated = true;
    out.status = status;
  };
  if (!body_wrench.allFinite()) return close_all(AllocationStatus::non_finite_input);

  detail::BoundedLp lp = valve_time_lp(matrix_);
  lp.b = body_wrench;
  detail::LpSolution s = detail::solve_bounded_lp(lp);
  out.torque_fraction = 1.0;
  out.force_fraction = 1.0;
  out.status = AllocationStatus::exact;
  if (!feasible(s)) {
    if (s.status == detail::LpStatus::iteration_limit) {
      return close_all(AllocationStatus::solver_failure);
    }
    // Torque first: largest alpha_T with (0, 0, alpha_T f_T) reachable.
    const Eigen::Vector3d torque(0.0, 0.0, body_wrench.z());
    const detail::LpSolution t =
        detail::max_reachable_fraction(lp, Eigen::Vector3d::Zero(), torque);
    // Then the force, its direction kept, on top of that torque.
    const double alpha_t = t.status == detail::LpStatus::optimal ? t.x[n] : 0.0;
    const Eigen::Vector3d force(body_wrench.x(), body_wrench.y(), 0.0);
    const detail::LpSolution f = detail::max_reachable_fraction(lp, alpha_t * torque, force);
    if (f.status != detail::LpStatus::optimal) return close_all(AllocationStatus::solver_failure);
    const double alpha_f = f.x[n];
    lp.b = Eigen::Vector3d(alpha_f * body_wrench.x(), alpha_f * body_wrench.y(),
                           alpha_t * body_wrench.z());
    s = detail::solve_bounded_lp(lp);
    // The target sits on the polytope's boundary; if rounding tips phase 1
    // over, the fraction LP's own openings reach it too (just not at least
    // valve time).
    if (!feasible(s)) s = f;
    out.torque_fraction = alpha_t;
    out.force_fraction = alpha_f;
    out.status = AllocationStatus::saturated;
  }
  out.saturated = out.status != AllocationStatus::exact;
  out.achieved_body.setZero();
  out.valve_time = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double opening = std::clamp(s.x[i], 0.0, 1.0);
    out.valve_force[i] = opening * layout_.thrusters[i].force;
    out.valve_time += opening;
    out.achieved_body += opening * matrix_.col(static_cast<Eigen::Index>(i));
  }
  out.achieved_inertial = out.achieved_body;
}

bool Allocator::reachable(const Eigen::Vector3d& body_wrench) const {
  if (!body_wrench.allFinite()) return false;
  detail::BoundedLp lp = valve_time_lp(matrix_);
  lp.b = body_wrench;
  return feasible(detail::solve_bounded_lp(lp));
}

}  // namespace smcpc::devices
