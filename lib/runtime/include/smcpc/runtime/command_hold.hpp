#pragma once
// The ideal actuator's rule for one agent, shared by ActuatorComponent (the
// in-process plant.model: discrete) and IdealActuatorGatewayCore (the same
// rule behind wrench frames), so that the two cannot drift apart:
//
// - Delay. A command's `step` already includes the actuator delay a_i (the
//   controller stamps it k + a_i); it is released at the first step >= that,
//   or >= the release step given with it (network.impairments' extra delay,
//   command_links.hpp). Of the commands released by a step the one with the
//   newest stamp is held; released ones older than it are dropped.
// - Hold. At step k the input is element k - step of the newest command
//   released, its last element beyond its end (eq. 26); zero before any
//   command has been released (u(k) = 0 for k < a_i), and zero while the
//   command held has fewer than three values.
// - Arrivals. A command for the step of one held or waiting is a duplicate:
//   the later arrival replaces it (as equal release steps of a DelayLine
//   come out in arrival order). One older than the command held is stale and
//   ignored: the hold never goes back to an older sequence. In lockstep
//   neither happens, since a controller publishes one command per step,
//   stamped k + a_i.
//
// No arithmetic touches the values: the input is an element of the
// sequence, bit for bit.

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include "smcpc/runtime/contract.hpp"

namespace smcpc::runtime {

/// What push() did with a command.
enum class CommandArrival : std::uint8_t {
  queued,     ///< a new step: waits for its step, then is held
  duplicate,  ///< the step of a command held or waiting: replaces it
  stale,      ///< older than the command held: ignored
};

class CommandHold {
 public:
  /// Files a command (its agent is not looked at). Allocates (a copy).
  CommandArrival push(const CommandSample& command) { return push(command, command.step); }
  /// The same, released at step `release` (>= its step) instead of its step.
  CommandArrival push(const CommandSample& command, Step release);

  /// Releases every command due by step k and returns u(k): f_x [N], f_y [N],
  /// f_T [N m], inertial frame. Steps increase from call to call.
  std::array<double, 3> input(Step k);

  /// True once a command has been released.
  bool holding() const noexcept { return held_.has_value(); }
  /// The first step of the command held (precondition holding()).
  Step held_step() const { return held_.value().step; }
  /// Commands waiting for their step.
  std::size_t pending() const noexcept { return pending_.size(); }

 private:
  struct Pending {
    Step release = 0;
    CommandSample command;
  };
  std::deque<Pending> pending_;  // ascending release (arrival order within one), one per step
  std::optional<CommandSample> held_;
};

}  // namespace smcpc::runtime
