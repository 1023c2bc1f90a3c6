#include "smcpc/devices/thrusters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bounded_simplex.hpp"

namespace smcpc::devices {
namespace {

// A direction must be a unit vector to this tolerance: the magnitude lives in
// `force`, and a sloppy norm would silently scale the thrust.
constexpr double kUnitTolerance = 1e-9;
// The smallest reach [N or N m] along an axis that still counts as "can
// produce this direction": anything smaller is rounding.
constexpr double kMinimumReach = 1e-9;

std::string thruster_name(std::size_t index) {
  return "thruster " + std::to_string(index + 1) + " (index " + std::to_string(index) + ")";
}

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument(what);
}

void validate_thruster(const Thruster& t, std::size_t i) {
  std::ostringstream msg;
  msg.precision(12);
  if (!t.position.allFinite()) {
    msg << thruster_name(i) << ": position (" << t.position.x() << ", " << t.position.y()
        << ") [m] is not finite";
    fail(msg.str());
  }
  if (!t.direction.allFinite()) {
    msg << thruster_name(i) << ": direction (" << t.direction.x() << ", " << t.direction.y()
        << ") is not finite";
    fail(msg.str());
  }
  const double norm = t.direction.norm();
  if (std::abs(norm - 1.0) > kUnitTolerance) {
    msg << thruster_name(i) << ": direction (" << t.direction.x() << ", " << t.direction.y()
        << ") is not a unit vector (norm " << norm << ", tolerance " << kUnitTolerance << ")";
    fail(msg.str());
  }
  if (!std::isfinite(t.force) || t.force <= 0.0) {
    msg << thruster_name(i) << ": force " << t.force << " [N] must be finite and > 0";
    fail(msg.str());
  }
  if (!std::isfinite(t.min_pulse) || t.min_pulse < 0.0) {
    msg << thruster_name(i) << ": min_pulse " << t.min_pulse << " [s] must be finite and >= 0";
    fail(msg.str());
  }
}

}  // namespace

ThrusterLayout paper_layout() {
  constexpr double kRadius = 0.15;  // [m], Table 1
  constexpr double kForce = 0.25;   // [N], Table 1
  const Eigen::Vector2d minus_y_block(0.0, -kRadius);
  const Eigen::Vector2d plus_y_block(0.0, kRadius);
  ThrusterLayout layout;
  const auto add = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& d) {
    Thruster t;
    t.position = p;
    t.direction = d;
    t.force = kForce;
    layout.thrusters.push_back(t);
  };
  add(minus_y_block, Eigen::Vector2d::UnitY());   // 1: +Y_b
  add(minus_y_block, Eigen::Vector2d::UnitX());   // 2: +X_b, +torque
  add(minus_y_block, -Eigen::Vector2d::UnitX());  // 3: -X_b, -torque
  add(plus_y_block, -Eigen::Vector2d::UnitY());   // 4: -Y_b
  add(plus_y_block, -Eigen::Vector2d::UnitX());   // 5: -X_b, +torque
  add(plus_y_block, Eigen::Vector2d::UnitX());    // 6: +X_b, -torque
  return layout;
}

double lever_arm(const Thruster& t) {
  return t.position.x() * t.direction.y() - t.position.y() * t.direction.x();
}

Eigen::Vector3d thruster_wrench(const Thruster& t) {
  return t.force * Eigen::Vector3d(t.direction.x(), t.direction.y(), lever_arm(t));
}

void validate_layout(const ThrusterLayout& layout) {
  const auto& ts = layout.thrusters;
  if (ts.empty()) fail("thruster layout is empty: at least 4 thrusters are needed to span R^3");
  if (ts.size() > kMaxThrusters) {
    fail("thruster layout has " + std::to_string(ts.size()) + " thrusters; at most " +
         std::to_string(kMaxThrusters) + " are supported");
  }
  for (std::size_t i = 0; i < ts.size(); ++i) validate_thruster(ts[i], i);

  // Positive spanning: the cone of the columns is R^3 iff it contains +/- each
  // axis. The reach along an axis is the largest alpha with alpha e_k = M s,
  // s in [0, 1]^n (capped at 1 N or 1 N m, which is plenty to decide).
  detail::BoundedLp lp;
  lp.columns = static_cast<int>(ts.size());
  for (std::size_t i = 0; i < ts.size(); ++i) {
    lp.A.col(static_cast<Eigen::Index>(i)) = thruster_wrench(ts[i]);
    lp.upper[i] = 1.0;
  }
  static constexpr const char* kAxis[3] = {"f_xb", "f_yb", "f_T"};
  for (int k = 0; k < 3; ++k) {
    for (const double sign : {1.0, -1.0}) {
      const Eigen::Vector3d v = sign * Eigen::Vector3d::Unit(k);
      const detail::LpSolution s = detail::max_reachable_fraction(lp, Eigen::Vector3d::Zero(), v);
      const double reach = s.status == detail::LpStatus::optimal ? s.x[lp.columns] : 0.0;
      if (!(reach > kMinimumReach)) {
        fail(std::string("thruster layout cannot produce a wrench along ") +
             (sign > 0 ? "+" : "-") + kAxis[k] + " (reach " + std::to_string(reach) +
             "): the thruster wrenches must positively span (f_xb, f_yb, f_T), otherwise some "
             "commanded wrench could never be approached");
      }
    }
  }
}

Eigen::Matrix3d rotation_body_to_inertial(double phi) {
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  Eigen::Matrix3d r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;  // eq. 3
  return r;
}

Eigen::Vector3d inertial_from_body(const Eigen::Vector3d& body_wrench, double phi) {
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  return {c * body_wrench.x() - s * body_wrench.y(), s * body_wrench.x() + c * body_wrench.y(),
          body_wrench.z()};
}

Eigen::Vector3d body_from_inertial(const Eigen::Vector3d& inertial_wrench, double phi) {
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  return {c * inertial_wrench.x() + s * inertial_wrench.y(),
          -s * inertial_wrench.x() + c * inertial_wrench.y(), inertial_wrench.z()};
}

}  // namespace smcpc::devices
