#pragma once
// Reference trajectories for one axis and for one agent (x [m], y [m], phi [rad]).
//
// The law's feed-forward needs the reference and its first two derivatives
// exactly (eqs 17-18, 36: V_d and V-dot_d), so every shape returns all three.
// Corners (the end of a ramp, the instant of a step) are taken from the right:
// at t == until a ramp holds, at t == at a step has switched. Their impulses in
// the derivatives are not represented (a sampled law cannot use them).

#include <array>
#include <variant>

namespace smcpc::control {

/// Value, first and second time derivative of a reference at one instant.
struct RefPoint {
  double value = 0.0;         ///< [m] or [rad]
  double rate = 0.0;          ///< [m/s] or [rad/s]
  double acceleration = 0.0;  ///< [m/s^2] or [rad/s^2]
};

struct ConstantRef {
  double value = 0.0;
};

/// start + rate * t for t < until, then holds start + rate * until.
struct RampRef {
  double start = 0.0;
  double rate = 0.0;   ///< [unit/s]
  double until = 0.0;  ///< [s]
};

/// `before` for t < at, `after` from t >= at.
struct StepRef {
  double before = 0.0;
  double after = 0.0;
  double at = 0.0;  ///< [s]
};

/// offset + amplitude * sin(2 pi t / period + phase).
struct SineRef {
  double offset = 0.0;
  double amplitude = 0.0;
  double period = 1.0;  ///< [s], > 0
  double phase = 0.0;   ///< [rad]
};

using AxisReference = std::variant<ConstantRef, RampRef, StepRef, SineRef>;

/// Evaluates one axis at time t [s].
RefPoint evaluate(const AxisReference& ref, double t);

/// One reference per output axis, in the order x, y, phi.
using AgentReference = std::array<AxisReference, 3>;

}  // namespace smcpc::control
