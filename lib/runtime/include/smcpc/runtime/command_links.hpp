#pragma once
// network.impairments on the command flow (controller to actuator), for every
// receiver of commands: ActuatorComponent, the actuator gateways and the
// in-process devices. A command's step already includes a_i, so the link's
// fixed delay here is 0: a command stamped j with extra delay e is released
// at step j + e, and a lost one never.

#include <optional>
#include <vector>

#include "smcpc/config/scenario.hpp"
#include "smcpc/runtime/contract.hpp"
#include "smcpc/runtime/impairment.hpp"

namespace smcpc::runtime {

class CommandLinks {
 public:
  CommandLinks() = default;  ///< every link perfect
  explicit CommandLinks(const config::Scenario& scenario);

  /// The step from which `command` may be used, or std::nullopt when the
  /// network lost it (counted in lost()). Agents outside the scenario: its
  /// own step.
  std::optional<Step> release(const CommandSample& command);

  /// Lockstep: the stamp of the newest command of `agent` that is usable by
  /// step k and newer than the one this returned before, if any (none before
  /// a_i: the first command is stamped a_i).
  std::optional<Step> due(AgentId agent, Step k);

  /// Commands lost, per agent index.
  long lost(AgentId agent) const;

 private:
  struct Agent {
    int a = 0;
    LinkImpairment link;
    Step last_due = -1;
    long lost = 0;
  };
  std::vector<Agent> agents_;
};

}  // namespace smcpc::runtime
