#include "smcpc/runtime/actuator_component.hpp"

namespace smcpc::runtime {

ActuatorComponent::ActuatorComponent(AgentId agent, Bus& bus, LinkImpairment link)
    : agent_(agent), bus_(bus), link_(std::move(link)) {
  bus_.subscribe(Handler<CommandSample>([this](const CommandSample& c) {
    // The sample's step already includes a_i: it is released when it
    // applies, or e steps later (network.impairments).
    if (c.agent != agent_) return;
    const Delivery d = link_.at(c.step);
    if (d.lost) {
      ++lost_;
      return;
    }
    hold_.push(c, c.step + d.extra);
  }));
}

void ActuatorComponent::step(Step k) {
  const auto u = hold_.input(k);
  bus_.publish(ActuationSample{agent_, k, u[0], u[1], u[2]});
}

}  // namespace smcpc::runtime
