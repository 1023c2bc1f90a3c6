#include "smcpc/runtime/actuator_component.hpp"

#include <algorithm>

namespace smcpc::runtime {

ActuatorComponent::ActuatorComponent(AgentId agent, Bus& bus) : agent_(agent), bus_(bus) {
  bus_.subscribe(Handler<CommandSample>([this](const CommandSample& c) {
    // The sample's step already includes a_i: it is released when it applies.
    if (c.agent == agent_) line_.push(c.step, c);
  }));
}

void ActuatorComponent::step(Step k) {
  line_.release(k, [this](CommandSample c) { latest_ = std::move(c); });
  ActuationSample out;
  out.agent = agent_;
  out.step = k;
  if (latest_ && !latest_->inputs.empty()) {
    const auto elements = static_cast<Step>(latest_->inputs.size() / 3);
    const auto e = static_cast<size_t>(std::clamp<Step>(k - latest_->step, 0, elements - 1));
    out.fx = latest_->inputs[3 * e];
    out.fy = latest_->inputs[3 * e + 1];
    out.torque = latest_->inputs[3 * e + 2];
  }
  bus_.publish(out);
}

}  // namespace smcpc::runtime
