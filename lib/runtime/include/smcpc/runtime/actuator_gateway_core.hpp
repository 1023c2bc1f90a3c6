#pragma once
// The logic of the USR-C322 stand-in (actuator gateway), without sockets:
// from the controllers' command sequences to one valve frame per agent per
// step. The executable and the in-process simulation feed it commands and
// poses from the bus and carry its frames to the valves (the plant).
//
// Rules, per agent, at step k:
//
// 1. Delay. A command's `step` already includes the actuator delay a_i (the
//    controller stamps it k + a_i); it is not used before that step, so a
//    command computed at step k applies from k + a_i, as ActuatorComponent's
//    delay line does.
// 2. The freshest command held at k is the accepted command with the largest
//    first step among those released by k (later arrivals win ties); one is
//    released at its first step, or later when the network delayed it
//    (on_command's `release`). Its age is k - first step.
//    A command older than the one held is ignored (counted as outdated).
// 3. Fresh: age 0, i.e. the controller's command for this very step arrived
//    within the actuator-delay budget. Holding (late or lost commands): age
//    1..fail_safe_steps; the matching element (age) of the held sequence is
//    applied, its last element beyond its end (eq. 26, networked predictive
//    compensation). A late command, newer than the one held, is taken at
//    once: it carries a newer measurement.
// 4. Fail-safe: age > fail_safe_steps, i.e. fail_safe_steps consecutive steps
//    have passed without a newer command. Every valve is closed and the
//    valve frame carries the fail-safe flag. It clears as soon as a command
//    within the budget is held again (normally a fresh one). Entering and
//    leaving are logged once each, with agent and step.
// 5. Waiting: before any command is held (start-up, k < a_i) the valves are
//    closed without the fail-safe flag (u(k) = 0 for k < a_i, as
//    ActuatorComponent).
// 6. Rejected commands (counted per agent and reason, logged on the 1st,
//    2nd, 4th, 8th ... of each reason): no elements, a size not a multiple of
//    three or above max_elements; a non-finite value; an element with
//    |(f_x, f_y)| > force_limit_factor x the layout's force reach (the sum of
//    every valve's thrust) or |f_T| > force_limit_factor x its torque reach
//    (sum of thrust x |lever arm|); a first step more than max_step_distance
//    from the current step (the last one run, start_step - 1 before any);
//    more than max_pending commands waiting for their first step.
// 7. Attitude. The element (inertial f_x, f_y, f_T) is rotated into the body
//    frame (eqs 2-3) with phi of the newest pose sample received (largest
//    step; the agent's initial attitude before any). The controller's own
//    phi-hat is not in the command, and the pose topic is what a gateway on
//    the table can know; in lockstep it is phi measured at the start of step
//    k, in realtime the newest frame the sensor gateway published.
// 8. Allocation and pulses: devices::Allocator (least valve time, saturation
//    keeps torque first), then devices::modulate_pulses (leading-edge PWM,
//    minimum pulse) into the valve frame. The frame's sequence is left 0:
//    the link that sends it numbers it.
//
// step() neither throws nor allocates once every buffer has grown to its
// working size (the first steps).

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "smcpc/devices/allocation.hpp"
#include "smcpc/devices/frames.hpp"
#include "smcpc/devices/pulses.hpp"
#include "smcpc/runtime/contract.hpp"

namespace smcpc::runtime {

enum class GatewayState : std::uint8_t {
  waiting,    ///< no command held yet: valves closed
  fresh,      ///< applying element 0 of the command for this step
  holding,    ///< late or lost: element `age` (or the last) of the freshest sequence held
  fail_safe,  ///< held sequence older than fail_safe_steps: every valve closed
};
std::string_view gateway_state_name(GatewayState state) noexcept;

enum class CommandReject : std::uint8_t {
  wrong_length,        ///< no element, size not a multiple of 3, or above max_elements
  non_finite,          ///< a NaN or an infinity
  force_out_of_range,  ///< above force_limit_factor x the layout's reach
  step_out_of_range,   ///< first step too far from the current step
  queue_full,          ///< max_pending commands already wait for their first step
};
inline constexpr std::size_t kCommandRejects = 5;
std::string_view command_reject_name(CommandReject reason) noexcept;

struct ActuatorGatewayOptions {
  double period = 0.2;                ///< T [s], 0 < T <= devices::kMaxPeriod
  int fail_safe_steps = 3;            ///< [steps] >= 0, steps bridged without a newer command
  std::size_t max_elements = 64;      ///< longest sequence accepted [elements], >= 1
  double force_limit_factor = 100.0;  ///< [-] > 0, rule 6
  Step max_step_distance = 1000;      ///< [steps] > 0, rule 6
  std::size_t max_pending = 64;       ///< commands waiting per agent, >= 1
  Step start_step = 0;                ///< the first step that will be run
};

/// One board the gateway drives.
struct GatewayAgent {
  AgentId agent = 0;  ///< index in the scenario (and in the valve frame's header, < 65536)
  std::string name;   ///< for log lines and the logger "gateway.actuator.<name>"
  devices::ThrusterLayout layout;  ///< at most devices::kMaxValves thrusters
  double initial_phi = 0.0;        ///< [rad] used before any pose sample
};

/// What the gateway did for one agent at one step.
struct ValveOutput {
  AgentId agent = 0;
  Step step = 0;
  GatewayState state = GatewayState::waiting;
  Step command_step = -1;  ///< first step of the sequence held (-1: none)
  int element = -1;        ///< element applied (-1: valves closed)
  /// The element applied, inertial (f_x [N], f_y [N], f_T [N m]); zero when closed.
  Eigen::Vector3d requested = Eigen::Vector3d::Zero();
  double phi = 0.0;  ///< [rad] attitude used for the rotation (rule 7)
  devices::AllocationResult allocation;
  devices::ValvePulses pulses;
  devices::ValveFrame frame;
};

struct GatewayCounters {
  std::uint64_t accepted = 0;  ///< commands kept
  std::uint64_t outdated = 0;  ///< commands older than the one held
  std::array<std::uint64_t, kCommandRejects> rejected{};
  std::uint64_t waiting_steps = 0;
  std::uint64_t fresh_steps = 0;
  std::uint64_t holding_steps = 0;
  std::uint64_t fail_safe_steps = 0;
  std::uint64_t fail_safe_entries = 0;  ///< transitions into fail-safe
  std::uint64_t saturated_steps = 0;    ///< allocation out of reach (saturation rule applied)
  std::uint64_t rejected_total() const noexcept;
};

class ActuatorGatewayCore {
 public:
  /// Throws std::invalid_argument naming the value: no agents, an agent
  /// twice or >= 65536, an invalid layout or one with more than kMaxValves
  /// thrusters, an option out of its range.
  ActuatorGatewayCore(std::vector<GatewayAgent> agents, ActuatorGatewayOptions options);
  ActuatorGatewayCore(const ActuatorGatewayCore&) = delete;
  ActuatorGatewayCore& operator=(const ActuatorGatewayCore&) = delete;
  ~ActuatorGatewayCore();

  bool serves(AgentId agent) const noexcept;

  /// A command from the bus. Commands for agents not served are ignored
  /// (std::nullopt, not counted); otherwise std::nullopt when it is kept or
  /// outdated, the reason when it is rejected. `release` (>= its step): the
  /// first step it may be used (network.impairments' extra delay; default
  /// its step). Never throws.
  std::optional<CommandReject> on_command(const CommandSample& command,
                                          std::optional<Step> release = std::nullopt);

  /// A pose from the bus: the attitude for rule 7. Non-finite or older poses,
  /// poses more than max_step_distance from the current step, and other
  /// agents are ignored.
  void on_pose(const PoseSample& pose) noexcept;

  /// Runs step k for every agent (rules 1-8); steps increase. The outputs
  /// are valid until the next call, one per agent in construction order.
  std::span<const ValveOutput> step(Step k);

  std::span<const ValveOutput> outputs() const noexcept { return outputs_; }
  /// Throws std::out_of_range for an agent not served.
  const GatewayCounters& counters(AgentId agent) const;
  GatewayState state(AgentId agent) const;
  const ActuatorGatewayOptions& options() const noexcept { return options_; }

 private:
  struct Board;
  Board& board(AgentId agent);
  const Board& board(AgentId agent) const;
  std::optional<CommandReject> check(const Board& b, const CommandSample& c) const;
  void reject(Board& b, const CommandSample& c, CommandReject reason);
  void run(Board& b, Step k, ValveOutput& out);

  ActuatorGatewayOptions options_;
  std::vector<std::unique_ptr<Board>> boards_;
  std::vector<ValveOutput> outputs_;
  Step current_;  // the last step run
};

}  // namespace smcpc::runtime
