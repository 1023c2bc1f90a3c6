#include "smcpc/runtime/discrete_plant.hpp"

namespace smcpc::runtime {

DiscretePlant::DiscretePlant(const std::vector<AgentPlan>& plans, Bus& bus) : bus_(bus) {
  for (const auto& p : plans) {
    Body b;
    b.model = p.plant;
    b.x.setZero();
    b.x.head<3>() = p.initial;  // at rest (start-up convention)
    b.u.setZero();
    bodies_.push_back(b);
  }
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
    const auto& x = bodies_[i].x;
    bus_.publish(PoseSample{static_cast<AgentId>(i), k, x[0], x[1], x[2]});
  }
}

void DiscretePlant::advance(Step k) {
  for (size_t i = 0; i < bodies_.size(); ++i) {
    auto& b = bodies_[i];
    const control::Vector3 u = b.u_step == k ? b.u : control::Vector3::Zero();
    TruthSample t;
    t.agent = static_cast<AgentId>(i);
    t.step = k;
    for (int n = 0; n < 6; ++n) t.state[static_cast<size_t>(n)] = b.x[n];
    for (int n = 0; n < 3; ++n) t.input[static_cast<size_t>(n)] = u[n];
    bus_.publish(t);
    b.x = b.model.A * b.x + b.model.B * u;
  }
}

}  // namespace smcpc::runtime
