#include "smcpc/runtime/actuator_component.hpp"

namespace smcpc::runtime {

ActuatorComponent::ActuatorComponent(AgentId agent, Bus& bus) : agent_(agent), bus_(bus) {
  bus_.subscribe(Handler<CommandSample>([this](const CommandSample& c) {
    // The sample's step already includes a_i: it is released when it applies.
    if (c.agent == agent_) hold_.push(c);
  }));
}

void ActuatorComponent::step(Step k) {
  const auto u = hold_.input(k);
  bus_.publish(ActuationSample{agent_, k, u[0], u[1], u[2]});
}

}  // namespace smcpc::runtime
