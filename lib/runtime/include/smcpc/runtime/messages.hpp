#pragma once
// The samples components exchange, as vendor-neutral domain types. Every
// sample names the agent it is about (its index in the scenario) and the step
// it belongs to. The DDS backends translate these to and from their generated
// wire types; nothing here knows about a vendor.

#include <array>
#include <cstdint>
#include <vector>

namespace smcpc::runtime {

using AgentId = std::uint32_t;
using Step = std::int64_t;

/// Sensor -> controller: the pose measured at `step` (inertial frame).
struct PoseSample {
  AgentId agent = 0;
  Step step = 0;
  double x = 0.0;    ///< [m]
  double y = 0.0;    ///< [m]
  double phi = 0.0;  ///< [rad]
};

/// Controller j -> controller i: j's predicted outputs, computed at step
/// `step` from data up to step - s_j; row r is for absolute step
/// first_step + r, three values (x [m], y [m], phi [rad]) per row.
struct PredictionSample {
  AgentId agent = 0;
  Step step = 0;
  Step first_step = 0;
  std::vector<double> rows;
};

/// Controller -> actuator: the predicted input sequence U-hat, oldest first;
/// element e (f_x [N], f_y [N], f_T [N m], inertial frame) applies at step
/// `step` + e. `step` already includes the actuator delay a_i.
struct CommandSample {
  AgentId agent = 0;
  Step step = 0;
  std::vector<double> inputs;
};

/// Actuator -> plant: the inertial-frame force and torque applied during
/// `step` (the in-process stand-in for the valve frames of the devices).
struct ActuationSample {
  AgentId agent = 0;
  Step step = 0;
  double fx = 0.0;      ///< [N]
  double fy = 0.0;      ///< [N]
  double torque = 0.0;  ///< [N m]
};

/// Plant -> recorder: the true state at the start of `step` and the input
/// applied during it. For recording only; never read by a controller.
struct TruthSample {
  AgentId agent = 0;
  Step step = 0;
  std::array<double, 6> state{};  ///< x [m], y [m], phi [rad], vx [m/s], vy [m/s], omega [rad/s]
  std::array<double, 3> input{};  ///< fx [N], fy [N], torque [N m]
};

}  // namespace smcpc::runtime
