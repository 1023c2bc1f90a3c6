#include "smcpc/devices/table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "gaussian_source.hpp"

namespace smcpc::devices {
namespace {

using State6 = Eigen::Matrix<double, 6, 1>;  // x, y, phi, v_x, v_y, omega

// Everything that is constant between two valve edges.
struct Piece {
  Eigen::Vector2d body_force;      // valves, body frame [N]
  Eigen::Vector2d inertial_force;  // disturbance, inertial frame [N]
  double torque;                   // valves + disturbance [N m]
  double inv_mass;                 // [1/kg]
  double inv_inertia;              // [1/(kg m^2)]
};

// The body force is rotated by the attitude at the evaluation instant (eqs
// 2-3 applied continuously), which is what couples attitude and translation.
State6 derivative(const State6& s, const Piece& p) {
  const double c = std::cos(s[2]);
  const double sn = std::sin(s[2]);
  State6 d;
  d << s[3], s[4], s[5],
      (c * p.body_force.x() - sn * p.body_force.y() + p.inertial_force.x()) * p.inv_mass,
      (sn * p.body_force.x() + c * p.body_force.y() + p.inertial_force.y()) * p.inv_mass,
      p.torque * p.inv_inertia;
  return d;
}

State6 rk4_step(const State6& s, const Piece& p, double h) {
  const State6 k1 = derivative(s, p);
  const State6 k2 = derivative(s + 0.5 * h * k1, p);
  const State6 k3 = derivative(s + 0.5 * h * k2, p);
  const State6 k4 = derivative(s + h * k3, p);
  return s + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument(what);
}

std::string str(double v) {
  std::ostringstream o;
  o.precision(12);
  o << v;
  return o.str();
}

void validate_disturbance(const TableDisturbance& d, std::size_t n) {
  if (!d.constant_force.allFinite()) {
    fail("table disturbance: constant_force (" + str(d.constant_force.x()) + ", " +
         str(d.constant_force.y()) + ") [N] is not finite");
  }
  if (!std::isfinite(d.constant_torque)) {
    fail("table disturbance: constant_torque " + str(d.constant_torque) + " [N m] is not finite");
  }
  if (!std::isfinite(d.random_force_sigma) || d.random_force_sigma < 0.0) {
    fail("table disturbance: random_force_sigma " + str(d.random_force_sigma) +
         " [N] must be finite and >= 0");
  }
  if (!std::isfinite(d.thrust_error_sigma) || d.thrust_error_sigma < 0.0) {
    fail("table disturbance: thrust_error_sigma " + str(d.thrust_error_sigma) +
         " must be finite and >= 0");
  }
  if (!d.thrust_error.empty() && d.thrust_error.size() != n) {
    fail("table disturbance: thrust_error has " + std::to_string(d.thrust_error.size()) +
         " entries but the layout has " + std::to_string(n) + " thrusters");
  }
  for (std::size_t i = 0; i < d.thrust_error.size(); ++i) {
    if (!std::isfinite(d.thrust_error[i]) || d.thrust_error[i] < -1.0) {
      fail("table disturbance: thrust_error of thruster " + std::to_string(i + 1) + " is " +
           str(d.thrust_error[i]) + "; it must be finite and >= -1");
    }
  }
}

}  // namespace

void validate_table(const TableParameters& params) {
  if (!std::isfinite(params.mass) || params.mass <= 0.0) {
    fail("table: mass " + str(params.mass) + " [kg] must be finite and > 0");
  }
  if (!std::isfinite(params.inertia) || params.inertia <= 0.0) {
    fail("table: inertia " + str(params.inertia) + " [kg m^2] must be finite and > 0");
  }
  if (params.min_substeps < 1) {
    fail("table: min_substeps " + std::to_string(params.min_substeps) + " must be >= 1");
  }
  validate_layout(params.layout);
}

BodyState integrate_period(const TableParameters& params, std::span<const double> thrust_error,
                           const BodyState& state, const ValvePulses& pulses,
                           const PeriodDisturbance& disturbance) {
  const auto& thrusters = params.layout.thrusters;
  const std::size_t n = thrusters.size();
  const double period = pulses.period;

  // Valve edges inside (0, T), sorted, plus both ends: the integrand is
  // smooth between consecutive entries.
  std::array<double, kMaxThrusters + 2> edges{};
  std::size_t count = 0;
  edges[count++] = 0.0;
  for (std::size_t i = 0; i < n && i < kMaxThrusters; ++i) {
    const double t = pulses.on_time[i];
    if (t > 0.0 && t < period) edges[count++] = t;
  }
  edges[count++] = period;
  std::sort(edges.begin(), edges.begin() + static_cast<std::ptrdiff_t>(count));
  count = static_cast<std::size_t>(
      std::unique(edges.begin(), edges.begin() + static_cast<std::ptrdiff_t>(count)) -
      edges.begin());

  const double max_step = period / static_cast<double>(params.min_substeps);
  State6 s;
  s << state.x, state.y, state.phi, state.v_x, state.v_y, state.omega;
  Piece piece{Eigen::Vector2d::Zero(), disturbance.force, 0.0, 1.0 / params.mass,
              1.0 / params.inertia};
  for (std::size_t e = 0; e + 1 < count; ++e) {
    const double a = edges[e];
    const double b = edges[e + 1];
    // Valve i is open on [0, on_time_i), so open over [a, b) iff on_time_i > a
    // (every on-time inside the period is an edge).
    piece.body_force.setZero();
    piece.torque = disturbance.torque;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(pulses.on_time[i] > a)) continue;
      const Thruster& t = thrusters[i];
      const double f = t.force * (1.0 + (thrust_error.empty() ? 0.0 : thrust_error[i]));
      piece.body_force += f * t.direction;
      piece.torque += f * lever_arm(t);
    }
    // The 1e-9 keeps an interval of exactly T / min_substeps (up to rounding)
    // from being split into one extra sub-step.
    const double steps = std::max(1.0, std::ceil((b - a) / max_step - 1e-9));
    const double h = (b - a) / steps;
    for (int k = 0; k < static_cast<int>(steps); ++k) s = rk4_step(s, piece, h);
  }
  return {s[0], s[1], s[2], s[3], s[4], s[5]};
}

TablePlant::TablePlant(TableParameters params, TableDisturbance disturbance)
    : params_(std::move(params)), disturbance_(std::move(disturbance)), engine_(disturbance_.seed) {
  validate_table(params_);
  const std::size_t n = params_.layout.thrusters.size();
  validate_disturbance(disturbance_, n);
  if (disturbance_.thrust_error.empty()) {
    // Drawn first, once, so the per-period stream that follows depends only
    // on the seed and the number of thrusters.
    thrust_error_.resize(n);
    for (double& e : thrust_error_) {
      e = std::max(-1.0, disturbance_.thrust_error_sigma * detail::standard_normal(engine_));
    }
  } else {
    thrust_error_ = disturbance_.thrust_error;
  }
}

BodyState TablePlant::advance(const BodyState& state, const ValvePulses& pulses) {
  const std::size_t n = params_.layout.thrusters.size();
  if (pulses.on_time.size() != n) {
    fail("table: pulses have " + std::to_string(pulses.on_time.size()) +
         " on-times but the layout has " + std::to_string(n) + " thrusters");
  }
  if (!std::isfinite(pulses.period) || pulses.period <= 0.0) {
    fail("table: pulse period " + str(pulses.period) + " [s] must be finite and > 0");
  }
  // Two draws every period, whatever sigma is, so the stream stays aligned.
  const double gx = detail::standard_normal(engine_);
  const double gy = detail::standard_normal(engine_);
  last_random_force_ = disturbance_.random_force_sigma * Eigen::Vector2d(gx, gy);
  const PeriodDisturbance d{disturbance_.constant_force + last_random_force_,
                            disturbance_.constant_torque};
  return integrate_period(params_, thrust_error_, state, pulses, d);
}

}  // namespace smcpc::devices
