#include "smcpc/runtime/lockstep_simulation.hpp"

namespace smcpc::runtime {

LockstepSimulation::LockstepSimulation(const config::Scenario& scenario, Bus& bus)
    : scenario_(scenario),
      plans_(plan_agents(scenario)),
      order_(controller_order(plans_)),
      recorder_(scenario, bus),
      counters_(plans_.size()) {
  // Subscription order (recorder, plant, controllers, actuators) is the one
  // the discrete model always had, so its runs stay the same bit for bit.
  const bool table = scenario.plant.model == config::PlantModel::table;
  if (!table) command_links_ = CommandLinks(scenario);
  if (table) {
    devices_ = std::make_unique<InProcessDevices>(scenario, bus);
  } else {
    plant_ = std::make_unique<DiscretePlant>(plans_, bus);
  }
  for (const auto& p : plans_) {
    controllers_.push_back(std::make_unique<ControllerComponent>(p, bus));
    if (!table) {
      actuators_.push_back(
          std::make_unique<ActuatorComponent>(static_cast<AgentId>(p.index), bus, command_links_));
    }
  }
}

void LockstepSimulation::run() {
  const Step steps = scenario_.timing.steps();
  for (Step k = 0; k < steps; ++k) {
    if (devices_) {
      devices_->measure(k);
    } else {
      plant_->publish_measurements(k);
    }
    for (int i : order_) {
      const auto status = controllers_[static_cast<size_t>(i)]->step(k);
      auto& c = counters_[static_cast<size_t>(i)];
      c.cooperation_waiting += status == control::StepStatus::cooperation_waiting ? 1 : 0;
      c.neighbor_rows_missing += status == control::StepStatus::neighbor_rows_missing ? 1 : 0;
    }
    if (devices_) {
      devices_->actuate(k);
    } else {
      for (auto& a : actuators_) a->step(k);
      plant_->advance(k);
    }
  }
}

}  // namespace smcpc::runtime
