#pragma once
// The whole scenario on one bus, in lockstep: per step k the plant publishes
// y(k), every controller computes step k (zero-delay sources first), every
// actuator publishes u(k), and the plant records the truth and advances. With
// the in-process bus this is the embedded default (`smcpc simulate`); the
// components are the ones the daemons host.
//
// plant.model selects what stands behind the controllers:
// - discrete: DiscretePlant (the exact model of section 3.3) and one
//   ActuatorComponent per agent, applying the commanded inertial input;
// - table: the device models in process (InProcessDevices): the table
//   physics with valve pulses, the VICON stand-in's stamping and the USR-C322
//   stand-in's allocation and fail-safe, with no network.

#include <memory>
#include <vector>

#include "smcpc/runtime/actuator_component.hpp"
#include "smcpc/runtime/controller_component.hpp"
#include "smcpc/runtime/discrete_plant.hpp"
#include "smcpc/runtime/in_process_devices.hpp"
#include "smcpc/runtime/trajectory.hpp"

namespace smcpc::runtime {

/// Steps in which a controller ran without its cooperative term.
struct ControllerCounters {
  long cooperation_waiting = 0;
  long neighbor_rows_missing = 0;
};

class LockstepSimulation {
 public:
  /// Throws std::invalid_argument with a message naming the scenario when
  /// the device models cannot be built (model table: an invalid thruster
  /// layout, for instance).
  LockstepSimulation(const config::Scenario& scenario, Bus& bus);

  /// Runs every step of the scenario.
  void run();

  const Trajectory& trajectory() const { return recorder_.trajectory(); }
  const std::vector<ControllerCounters>& counters() const { return counters_; }
  const std::vector<AgentPlan>& plans() const { return plans_; }
  /// The device models (model table), nullptr with model discrete.
  const InProcessDevices* devices() const { return devices_.get(); }

 private:
  const config::Scenario& scenario_;
  std::vector<AgentPlan> plans_;
  std::vector<int> order_;
  Recorder recorder_;
  std::unique_ptr<DiscretePlant> plant_;       // model discrete
  std::unique_ptr<InProcessDevices> devices_;  // model table
  std::vector<std::unique_ptr<ControllerComponent>> controllers_;
  CommandLinks command_links_;  // network.impairments on the commands (discrete)
  std::vector<std::unique_ptr<ActuatorComponent>> actuators_;
  std::vector<ControllerCounters> counters_;
};

}  // namespace smcpc::runtime
