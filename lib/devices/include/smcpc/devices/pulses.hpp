#pragma once
// Valve pulses: how a valve force is realised by an on/off valve over one
// control period T (pulse-width modulation).
//
// - Width: a valve force f_i [N] over a period T [s] becomes an on-time
//     t_i = f_i / force_i * T,
//   so the mean force over the period is f_i.
// - Alignment: leading edge. Every valve opens at the start of the period and
//   closes at t_i (the valve of thruster i is open on [0, t_i)). The mean is
//   exact; the position moves differently from a constant force of the same
//   mean (the impulse comes early), which table.hpp models.
// - Minimum pulse: a valve cannot open for less than its min_pulse [s]. An
//   on-time below min_pulse / 2 becomes 0 (valve stays shut); one in
//   [min_pulse / 2, min_pulse) becomes min_pulse; so the realised impulse is
//   the nearest realisable one. The result is then clamped to [0, T]. Only the
//   opening is limited: a short closed gap before the next period's leading
//   edge is left as commanded.
// - Non-finite or negative forces give a shut valve, forces above force_i a
//   fully open one.
//
// Contract: sizes must match the layout and T must be finite and > 0; a
// mismatch is a wiring error and throws std::invalid_argument (the values
// come from set-up, not from the step).

#include <span>
#include <vector>

#include <Eigen/Core>

#include "smcpc/devices/allocation.hpp"
#include "smcpc/devices/thrusters.hpp"

namespace smcpc::devices {

struct ValvePulses {
  std::vector<double> on_time;  ///< [s] per thruster (index i = thruster i + 1), in [0, period]
  double period = 0.0;          ///< T [s]
};

/// The minimum-pulse and clamping rule above for one valve: requested
/// on-time [s], min_pulse [s], period [s] -> realised on-time [s].
double shape_on_time(double requested_on_time, double min_pulse, double period);

/// valve_force [N] per thruster -> on-times over one period T [s].
ValvePulses modulate_pulses(std::span<const double> valve_force, const ThrusterLayout& layout,
                            double period);

/// Same, into `out` (no heap allocation once out.on_time has capacity).
void modulate_pulses(std::span<const double> valve_force, const ThrusterLayout& layout,
                     double period, ValvePulses& out);

/// Pulses of an allocation's valve forces.
ValvePulses modulate_pulses(const AllocationResult& allocation, const ThrusterLayout& layout,
                            double period);

/// Mean body wrench (f_xb, f_yb, f_T) [N, N, N m] over the period that the
/// pulses realise with nominal thrust: sum_i (t_i / T) thruster_wrench(i).
/// Compare with AllocationResult::achieved_body to report what the minimum
/// pulse cost.
Eigen::Vector3d mean_body_wrench(const ValvePulses& pulses, const ThrusterLayout& layout);

}  // namespace smcpc::devices
