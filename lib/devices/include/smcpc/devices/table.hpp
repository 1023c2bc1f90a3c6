#pragma once
// Rigid-body motion of one ABS on the granite table over one control period:
// the true plant behind the valves (section 3.2, eq. 1 in continuous time,
// with the body-to-inertial rotation of eqs 2-3 applied at every instant).
//
//   m (v_x, v_y)' = R(phi(t)) F_b(t) + f_dist,   J omega' = f_T(t) + tau_dist,
//   F_b(t) = sum over open valves of force_i (1 + e_i) direction_i  [N, body],
//   f_T(t) = sum over open valves of force_i (1 + e_i) lever_arm_i  [N m],
//
// valve i open on [0, on_time_i) (leading-edge pulses, pulses.hpp). Because
// the attitude turns while the valves fire, the inertial force is not the
// rotated mean: this is the nonlinear coupling the discrete model of eq. 1
// leaves out. The period is split at every valve edge, so the integrand is
// smooth on each piece, and each piece is integrated with classical RK4 in
// equal sub-steps no longer than T / min_substeps.
//
// Randomness: one std::mt19937_64 per TablePlant, seeded with
// TableDisturbance::seed. The construction draws the thrust errors (one
// normal per thruster, when not given), then every advance() draws two
// normals for that period's random force, whatever the sigmas are. So the
// same parameters, seed and inputs give the same run bit for bit; the
// uniform and normal transforms are our own, so the stream does not depend on
// the standard library's distributions either.

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "smcpc/devices/pulses.hpp"
#include "smcpc/devices/thrusters.hpp"

namespace smcpc::devices {

/// State of one ABS, inertial frame.
struct BodyState {
  double x = 0.0;      ///< d_x [m]
  double y = 0.0;      ///< d_y [m]
  double phi = 0.0;    ///< attitude, X to X_b [rad], not wrapped
  double v_x = 0.0;    ///< [m/s]
  double v_y = 0.0;    ///< [m/s]
  double omega = 0.0;  ///< [rad/s]
};

struct TableParameters {
  double mass = 19.5;                      ///< m [kg], > 0 (Table 1, ABS 1)
  double inertia = 0.198;                  ///< J [kg m^2], > 0 (Table 1, ABS 1)
  ThrusterLayout layout = paper_layout();  ///< must pass validate_layout
  int min_substeps = 10;                   ///< RK4 sub-steps per period, >= 1
};

/// Disturbances of the table; the defaults switch every one off.
struct TableDisturbance {
  /// Constant inertial force [N] (a tilted table: m g sin(tilt)).
  Eigen::Vector2d constant_force = Eigen::Vector2d::Zero();
  double constant_torque = 0.0;  ///< constant torque about Z [N m]
  /// Standard deviation [N], per inertial axis, of a random force drawn anew
  /// each period and held over it (dust under the air bearing), >= 0.
  double random_force_sigma = 0.0;
  /// Relative thrust error e_i of each valve, fixed for the run (valve i
  /// gives force_i (1 + e_i)). Empty: drawn once from N(0, thrust_error_sigma)
  /// at construction (clamped to >= -1). Otherwise one entry per thruster,
  /// each finite and >= -1.
  std::vector<double> thrust_error;
  double thrust_error_sigma = 0.0;  ///< [-], >= 0; used when thrust_error is empty
  std::uint64_t seed = 0;           ///< seeds the run's std::mt19937_64
};

/// What acts on the body during one period besides the valves, held constant.
struct PeriodDisturbance {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  ///< inertial [N]
  double torque = 0.0;                              ///< [N m]
};

/// Throws std::invalid_argument naming the value: mass, inertia not finite or
/// <= 0, min_substeps < 1, or an invalid layout (validate_layout).
void validate_table(const TableParameters& params);

/// One period of the motion above, deterministic. thrust_error: empty (no
/// error) or one relative error per thruster. Preconditions (not checked in
/// this hot path): params validated, pulses.period finite and > 0, one on-time
/// per thruster in [0, period]; TablePlant checks them for you. Allocates
/// nothing.
BodyState integrate_period(const TableParameters& params, std::span<const double> thrust_error,
                           const BodyState& state, const ValvePulses& pulses,
                           const PeriodDisturbance& disturbance);

/// One ABS on the table with its disturbances and its random stream.
class TablePlant {
 public:
  /// Validates both arguments (std::invalid_argument naming the value) and
  /// draws the thrust errors if they are not given.
  explicit TablePlant(TableParameters params, TableDisturbance disturbance = {});

  /// Advances `state` by one period of `pulses`: draws this period's random
  /// force, then integrate_period(). Throws std::invalid_argument if the
  /// pulses do not fit the layout or the period is not finite and > 0 (a
  /// wiring error, not a run-time condition).
  BodyState advance(const BodyState& state, const ValvePulses& pulses);

  const TableParameters& parameters() const { return params_; }
  const TableDisturbance& disturbance() const { return disturbance_; }
  /// The fixed relative thrust error of each valve [-].
  std::span<const double> thrust_error() const { return thrust_error_; }
  /// The random force drawn for the last period, inertial [N].
  const Eigen::Vector2d& last_random_force() const { return last_random_force_; }

 private:
  TableParameters params_;
  TableDisturbance disturbance_;
  std::vector<double> thrust_error_;
  Eigen::Vector2d last_random_force_ = Eigen::Vector2d::Zero();
  std::mt19937_64 engine_;
};

}  // namespace smcpc::devices
