#include "smcpc/runtime/actuator_component.hpp"

namespace smcpc::runtime {

ActuatorComponent::ActuatorComponent(AgentId agent, Bus& bus, CommandLinks& links)
    : agent_(agent), bus_(bus), links_(links) {
  bus_.subscribe(Handler<CommandSample>([this](const CommandSample& c) {
    // The sample's step already includes a_i: it is released when it
    // applies, or e steps later (network.impairments).
    if (c.agent != agent_) return;
    if (const auto release = links_.release(c)) hold_.push(c, *release);
  }));
}

void ActuatorComponent::step(Step k) {
  const auto u = hold_.input(k);
  bus_.publish(ActuationSample{agent_, k, u[0], u[1], u[2]});
}

}  // namespace smcpc::runtime
