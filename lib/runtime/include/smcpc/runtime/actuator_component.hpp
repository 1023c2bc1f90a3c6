#pragma once
// The actuator side of one agent: commands pass through the actuator delay
// line; at step k the input is the element for step k of the newest command
// released, held at its last element beyond the sequence (eq. 26), and zero
// before any command has arrived (u(k) = 0 for k < a_i). The rule is
// CommandHold's (command_hold.hpp), which IdealActuatorGatewayCore follows as
// well.

#include "smcpc/runtime/command_hold.hpp"
#include "smcpc/runtime/contract.hpp"
#include "smcpc/runtime/impairment.hpp"

namespace smcpc::runtime {

class ActuatorComponent {
 public:
  /// `link`: network.impairments on this agent's commands (default: none).
  ActuatorComponent(AgentId agent, Bus& bus, LinkImpairment link = {});
  ActuatorComponent(const ActuatorComponent&) = delete;
  ActuatorComponent& operator=(const ActuatorComponent&) = delete;

  /// Publishes the actuation for step k.
  void step(Step k);
  /// Commands the network lost.
  long commands_lost() const { return lost_; }

 private:
  AgentId agent_;
  Bus& bus_;
  CommandHold hold_;
  LinkImpairment link_;
  long lost_ = 0;
};

}  // namespace smcpc::runtime
