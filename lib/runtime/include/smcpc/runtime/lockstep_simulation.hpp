#pragma once
// The whole scenario on one bus, in lockstep: per step k the plant publishes
// y(k), every controller computes step k (zero-delay sources first), every
// actuator publishes u(k), and the plant records the truth and advances. With
// the in-process bus this is the embedded default (`smcpc simulate`); the
// components are the ones the daemons host.

#include <memory>
#include <vector>

#include "smcpc/runtime/actuator_component.hpp"
#include "smcpc/runtime/controller_component.hpp"
#include "smcpc/runtime/discrete_plant.hpp"
#include "smcpc/runtime/trajectory.hpp"

namespace smcpc::runtime {

/// Steps in which a controller ran without its cooperative term.
struct ControllerCounters {
  long cooperation_waiting = 0;
  long neighbor_rows_missing = 0;
};

class LockstepSimulation {
 public:
  LockstepSimulation(const config::Scenario& scenario, Bus& bus);

  /// Runs every step of the scenario.
  void run();

  const Trajectory& trajectory() const { return recorder_.trajectory(); }
  const std::vector<ControllerCounters>& counters() const { return counters_; }
  const std::vector<AgentPlan>& plans() const { return plans_; }

 private:
  const config::Scenario& scenario_;
  std::vector<AgentPlan> plans_;
  std::vector<int> order_;
  Recorder recorder_;
  DiscretePlant plant_;
  std::vector<std::unique_ptr<ControllerComponent>> controllers_;
  std::vector<std::unique_ptr<ActuatorComponent>> actuators_;
  std::vector<ControllerCounters> counters_;
};

}  // namespace smcpc::runtime
