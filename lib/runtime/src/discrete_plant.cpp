#include "smcpc/runtime/discrete_plant.hpp"

namespace smcpc::runtime {

DiscreteBody::DiscreteBody(const AgentPlan& plan) : model_(plan.plant) {
  x_.setZero();
  x_.head<3>() = plan.initial;  // at rest (start-up convention)
}

PoseSample DiscreteBody::measurement(AgentId agent, Step k) const noexcept {
  return PoseSample{agent, k, x_[0], x_[1], x_[2]};
}

TruthSample DiscreteBody::truth(AgentId agent, Step k, const control::Vector3& u) const noexcept {
  TruthSample t;
  t.agent = agent;
  t.step = k;
  for (int n = 0; n < 6; ++n) t.state[static_cast<size_t>(n)] = x_[n];
  for (int n = 0; n < 3; ++n) t.input[static_cast<size_t>(n)] = u[n];
  return t;
}

void DiscreteBody::step(const control::Vector3& u) noexcept {
  x_ = model_.A * x_ + model_.B * u;
}

DiscretePlant::DiscretePlant(const std::vector<AgentPlan>& plans, Bus& bus) : bus_(bus) {
  for (const auto& p : plans) bodies_.push_back(Body{DiscreteBody(p), control::Vector3::Zero()});
  bus_.subscribe(Handler<ActuationSample>([this](const ActuationSample& a) {
    if (a.agent < bodies_.size()) {
      auto& b = bodies_[a.agent];
      b.u = {a.fx, a.fy, a.torque};
      b.u_step = a.step;
    }
  }));
}

void DiscretePlant::publish_measurements(Step k) {
  for (size_t i = 0; i < bodies_.size(); ++i) {
    bus_.publish(bodies_[i].body.measurement(static_cast<AgentId>(i), k));
  }
}

void DiscretePlant::advance(Step k) {
  for (size_t i = 0; i < bodies_.size(); ++i) {
    auto& b = bodies_[i];
    const control::Vector3 u = b.u_step == k ? b.u : control::Vector3::Zero();
    bus_.publish(b.body.truth(static_cast<AgentId>(i), k, u));
    b.body.step(u);
  }
}

}  // namespace smcpc::runtime
