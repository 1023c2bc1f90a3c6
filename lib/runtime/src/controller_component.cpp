#include "smcpc/runtime/controller_component.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace smcpc::runtime {
namespace {

// The poses a step can take at once: more than this many released together
// are still taken, the vector then grows once.
constexpr std::size_t kReleasedPoses = 32;

bool every_hundredth(long n) {
  return n == 1 || n % 100 == 0;
}

}  // namespace

ControllerComponent::ControllerComponent(const AgentPlan& plan, Bus& bus)
    : plan_(plan),
      bus_(bus),
      core_(plan.controller),
      neighbor_lines_(plan.neighbors.size()),
      latest_(plan.neighbors.size()),
      views_(plan.neighbors.size()),
      measured_(plan.initial),
      silent_(plan.neighbors.size(), false) {
  core_.reset(plan.initial);
  released_.reserve(kReleasedPoses);
  command_.agent = agent();
  prediction_.agent = agent();
  bus_.subscribe(Handler<PoseSample>([this](const PoseSample& p) { on_pose(p); }));
  bus_.subscribe(
      Handler<PredictionSample>([this](const PredictionSample& p) { on_prediction(p); }));
}

void ControllerComponent::on_pose(const PoseSample& p) {
  if (p.agent != agent()) return;
  const Delivery d = plan_.pose_link.at(p.step);
  if (d.lost) {
    ++poses_lost_;
    return;
  }
  sensor_line_.push(p.step + plan_.s + d.extra, p);  // sensor link delay s_i (+ e)
}

void ControllerComponent::on_prediction(const PredictionSample& p) {
  for (size_t n = 0; n < plan_.neighbors.size(); ++n) {
    auto& link = plan_.neighbors[n];
    if (static_cast<AgentId>(link.agent) != p.agent) continue;
    const Delivery d = link.link.at(p.step);
    if (d.lost) {
      ++predictions_lost_;
      continue;
    }
    neighbor_lines_[n].push(p.step + link.delay + d.extra, p);  // c_ij (+ e)
  }
}

std::optional<Step> ControllerComponent::pose_due(Step k) {
  return plan_.pose_link.newest_usable(k, plan_.s, measured_step_);
}

std::optional<Step> ControllerComponent::prediction_due(Step k, std::size_t n) {
  auto& link = plan_.neighbors.at(n);
  return link.link.newest_usable(k, link.delay, latest_[n] ? latest_[n]->step : -1);
}

bool ControllerComponent::take_poses(Step k) {
  released_.clear();
  sensor_line_.release(k, [this](PoseSample p) {
    if (p.step > measured_step_) {
      released_.push_back(p);
    } else {
      ++measurements_ignored_;  // older than the one used: overtaken
    }
  });
  // Several at once only when extra delays let samples overtake: oldest first.
  std::sort(released_.begin(), released_.end(),
            [](const PoseSample& a, const PoseSample& b) { return a.step < b.step; });
  const Step due = k - plan_.s;
  bool now = false;
  for (const PoseSample& p : released_) {
    if (p.step <= measured_step_) continue;  // the same step twice
    const control::Vector3 y{p.x, p.y, p.phi};
    if (p.step == due) {
      now = true;
    } else if (core_.revise_measurement(p.step + plan_.s, y)) {
      ++measurements_revised_;  // late: the observer re-runs from its step
    } else if (++measurements_ignored_ == 1 || measurements_ignored_ % 100 == 0) {
      spdlog::warn(
          "agent={} step={} pose of step {} came too late for the observer's memory ({} "
          "so far)",
          plan_.name, k, p.step, measurements_ignored_);
    }
    before_ = measured_;
    before_step_ = measured_step_;
    measured_ = y;
    measured_step_ = p.step;
  }
  return now;
}

bool ControllerComponent::warm_start(Step k) {
  const Step due = k - plan_.s;
  if (measured_step_ != due || before_step_ != due - 1 || due < 1) return false;
  // x-hat(k-s|k-s-1): the pose of k - s and the velocity of the last step.
  control::Vector6 x;
  x.head<3>() = measured_;
  x.tail<3>() = (measured_ - before_) / plan_.controller.model.T;
  core_.set_state(x, control::VectorX::Zero(core_.past_inputs().size()));
  spdlog::info(
      "agent={} step={} started mid-run after {} steps: observer from the poses of steps "
      "{} and {}",
      plan_.name, k, warm_up_steps_, due - 1, due);
  return true;
}

void ControllerComponent::update_neighbor(Step k, std::size_t n) {
  neighbor_lines_[n].release(k, [&](PredictionSample p) {
    if (!latest_[n] || p.step > latest_[n]->step) latest_[n] = std::move(p);
  });
  auto& v = views_[n];
  const auto& link = plan_.neighbors[n];
  const Step due = k - link.delay;  // the prediction due now is from k - c_ij
  bool silent = false;
  if (due >= 0) {
    const auto& held = latest_[n];
    const bool covers =
        held && held->first_step <= core_.first_row_needed(k) &&
        held->first_step + static_cast<Step>(held->rows.size() / 3) - 1 >= core_.last_row_needed(k);
    silent = !covers || due - held->step > plan_.neighbor_timeout;
  }
  if (silent != silent_[n]) {
    silent_[n] = silent;
    const auto& name = plan_.neighbors[n].agent;
    const Step newest = latest_[n] ? latest_[n]->step : -1;
    if (silent) {
      ++neighbor_dropouts_;
      spdlog::warn(
          "agent={} step={} neighbour {}: newest prediction of step {} (due: {}) does not cover "
          "steps {}..{} or is more than controller.neighbor_timeout = {} steps old: out of the "
          "cooperative term (W_ij = 0)",
          plan_.name, k, name, newest, due, core_.first_row_needed(k), core_.last_row_needed(k),
          plan_.neighbor_timeout);
    } else {
      spdlog::info(
          "agent={} step={} neighbour {}: prediction of step {} usable again: back in the "
          "cooperative term",
          plan_.name, k, name, newest);
    }
  }
  v.silent = silent;
  v.present = latest_[n].has_value();
  if (v.present) {
    v.first_step = latest_[n]->first_step;
    v.rows = static_cast<int>(latest_[n]->rows.size() / 3);
    v.data = latest_[n]->rows.data();
  }
}

control::StepStatus ControllerComponent::step(Step k) {
  if (first_step_ < 0) {
    first_step_ = k;
    warming_ = k > 0;
  }
  const bool now = take_poses(k);
  for (size_t n = 0; n < neighbor_lines_.size(); ++n) update_neighbor(k, n);
  if (warming_) {
    if (!warm_start(k)) {
      ++warm_up_steps_;
      return control::StepStatus::cooperation_waiting;  // nothing computed, nothing published
    }
    warming_ = false;
  }
  control::StepStatus status = control::StepStatus::ok;
  if (k - plan_.s < 0) {
    // Before the first measurement is due (k < s_i) the agent is at rest at
    // its initial pose: y(k - s) = y(0) (start-up convention).
    status = core_.step(k, plan_.initial, views_);
  } else if (now) {
    status = core_.step(k, measured_, views_);
  } else {
    // Not there (late or lost): the observer predicts it (see the header).
    if (every_hundredth(++measurements_missing_)) {
      spdlog::warn("agent={} step={} pose of step {} missing: the observer predicts it ({} so far)",
                   plan_.name, k, k - plan_.s, measurements_missing_);
    }
    status = core_.step_without_measurement(k, views_);
  }

  // U-hat is newest first; the wire carries it oldest first from step k + a_i
  // (the real actuator delay: with prediction off the core believes a = 0).
  const auto& u_hat = core_.u_hat();
  const auto blocks = static_cast<int>(u_hat.size() / 3);
  command_.step = k + plan_.a;
  command_.inputs.resize(u_hat.size());
  for (int b = 0; b < blocks; ++b) {
    for (int axis = 0; axis < 3; ++axis) {
      command_.inputs[(3 * static_cast<size_t>(b)) + static_cast<size_t>(axis)] =
          u_hat[3 * (blocks - 1 - b) + axis];
    }
  }
  if (plan_.hold_command_tail) {
    // What an actuator applies while newer commands are late or lost: the
    // first element again (see the header).
    for (std::size_t i = 3; i < command_.inputs.size(); ++i)
      command_.inputs[i] = command_.inputs[i % 3];
  }
  bus_.publish(command_);

  const auto& y_pred = core_.predicted_outputs();
  const auto rows = static_cast<int>(y_pred.size() / 3);
  prediction_.step = k;
  prediction_.first_step = core_.first_prediction_step();
  prediction_.rows.resize(y_pred.size());
  for (int r = 0; r < rows; ++r) {
    for (int axis = 0; axis < 3; ++axis) {
      prediction_.rows[(3 * static_cast<size_t>(r)) + static_cast<size_t>(axis)] =
          y_pred[3 * (rows - 1 - r) + axis];
    }
  }
  bus_.publish(prediction_);
  return status;
}

}  // namespace smcpc::runtime
