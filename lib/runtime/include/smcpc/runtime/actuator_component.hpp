#pragma once
// The actuator side of one agent: commands pass through the actuator delay
// line; at step k the input is the element for step k of the newest command
// released, held at its last element beyond the sequence (eq. 26), and zero
// before any command has arrived (u(k) = 0 for k < a_i). The rule is
// CommandHold's (command_hold.hpp), which IdealActuatorGatewayCore follows as
// well.

#include "smcpc/runtime/command_hold.hpp"
#include "smcpc/runtime/command_links.hpp"
#include "smcpc/runtime/contract.hpp"

namespace smcpc::runtime {

class ActuatorComponent {
 public:
  /// `links`: network.impairments on the commands (they count what they
  /// lose); it must outlive the component.
  ActuatorComponent(AgentId agent, Bus& bus, CommandLinks& links);
  ActuatorComponent(const ActuatorComponent&) = delete;
  ActuatorComponent& operator=(const ActuatorComponent&) = delete;

  /// Publishes the actuation for step k.
  void step(Step k);

 private:
  AgentId agent_;
  Bus& bus_;
  CommandHold hold_;
  CommandLinks& links_;
};

}  // namespace smcpc::runtime
