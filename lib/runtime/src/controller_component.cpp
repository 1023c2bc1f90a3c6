#include "smcpc/runtime/controller_component.hpp"

namespace smcpc::runtime {

ControllerComponent::ControllerComponent(const AgentPlan& plan, Bus& bus)
    : plan_(plan),
      bus_(bus),
      core_(plan.controller),
      neighbor_lines_(plan.neighbors.size()),
      latest_(plan.neighbors.size()),
      views_(plan.neighbors.size()),
      measured_(plan.initial) {
  core_.reset(plan.initial);
  command_.agent = agent();
  prediction_.agent = agent();
  bus_.subscribe(Handler<PoseSample>([this](const PoseSample& p) { on_pose(p); }));
  bus_.subscribe(
      Handler<PredictionSample>([this](const PredictionSample& p) { on_prediction(p); }));
}

void ControllerComponent::on_pose(const PoseSample& p) {
  if (p.agent != agent()) return;
  sensor_line_.push(p.step + plan_.s, p);  // sensor link delay s_i
}

void ControllerComponent::on_prediction(const PredictionSample& p) {
  for (size_t n = 0; n < plan_.neighbors.size(); ++n) {
    if (static_cast<AgentId>(plan_.neighbors[n].agent) == p.agent) {
      neighbor_lines_[n].push(p.step + plan_.neighbors[n].delay, p);  // c_ij
    }
  }
}

control::StepStatus ControllerComponent::step(Step k) {
  // Before the first measurement is released (k < s_i) the agent is at rest
  // at its initial pose: y(k - s) = y(0) (start-up convention).
  sensor_line_.release(k, [this](PoseSample p) { measured_ = {p.x, p.y, p.phi}; });
  for (size_t n = 0; n < neighbor_lines_.size(); ++n) {
    neighbor_lines_[n].release(k, [&](PredictionSample p) { latest_[n] = std::move(p); });
    auto& v = views_[n];
    v.present = latest_[n].has_value();
    if (v.present) {
      v.first_step = latest_[n]->first_step;
      v.rows = static_cast<int>(latest_[n]->rows.size() / 3);
      v.data = latest_[n]->rows.data();
    }
  }
  const control::StepStatus status = core_.step(k, measured_, views_);

  // U-hat is newest first; the wire carries it oldest first from step k + a_i
  // (the real actuator delay: with prediction off the core believes a = 0).
  const auto& u_hat = core_.u_hat();
  const auto blocks = static_cast<int>(u_hat.size() / 3);
  command_.step = k + plan_.a;
  command_.inputs.resize(u_hat.size());
  for (int b = 0; b < blocks; ++b) {
    for (int axis = 0; axis < 3; ++axis) {
      command_.inputs[static_cast<size_t>(3 * b + axis)] = u_hat[3 * (blocks - 1 - b) + axis];
    }
  }
  bus_.publish(command_);

  const auto& y_pred = core_.predicted_outputs();
  const auto rows = static_cast<int>(y_pred.size() / 3);
  prediction_.step = k;
  prediction_.first_step = core_.first_prediction_step();
  prediction_.rows.resize(y_pred.size());
  for (int r = 0; r < rows; ++r) {
    for (int axis = 0; axis < 3; ++axis) {
      prediction_.rows[static_cast<size_t>(3 * r + axis)] = y_pred[3 * (rows - 1 - r) + axis];
    }
  }
  bus_.publish(prediction_);
  return status;
}

}  // namespace smcpc::runtime
