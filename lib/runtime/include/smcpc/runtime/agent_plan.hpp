#pragma once
// From a validated scenario to what each agent's controller and plant need:
// the controller specification (model, observer gain, gains, horizons, the
// delays it compensates, neighbour weights and references), the real link
// delays, and the true plant.

#include <string>
#include <vector>

#include "smcpc/config/scenario.hpp"
#include "smcpc/control/controller.hpp"
#include "smcpc/control/network_loop.hpp"
#include "smcpc/runtime/impairment.hpp"

namespace smcpc::runtime {

struct NeighborLinkPlan {
  int agent = 0;            ///< neighbour index j
  int delay = 0;            ///< c_ij [steps]
  bool same_cloud = false;  ///< c_ij came from d (intra-cloud) rather than n
  LinkImpairment link;      ///< network.impairments on j's predictions to i
};

struct AgentPlan {
  int index = 0;
  int paper_cbar = 0;  ///< what eq. 26 gives; controller.shape.cbar may be larger
  std::string name;
  int a = 0;                 ///< real actuator delay [steps]
  int s = 0;                 ///< real sensor delay [steps]
  int neighbor_timeout = 5;  ///< controller.neighbor_timeout [steps]
  /// controller.command_tail: hold (the first element repeated) or the
  /// predicted U-hat after the first element.
  bool hold_command_tail = true;
  std::vector<NeighborLinkPlan> neighbors;
  LinkImpairment pose_link;     ///< network.impairments on i's poses (sensor to controller)
  LinkImpairment command_link;  ///< network.impairments on i's commands (controller to actuator)
  control::ControllerSpec controller;
  control::AbsModel plant;
  control::Vector3 initial;  ///< x, y, phi at rest before t = 0
};

/// The paper's cbar_i = abar_i - a_i + c_i (eq. 26) over i's own neighbours,
/// with the delays the controllers compensate; 0 without neighbours.
int paper_cbar(const config::Scenario& scenario, int agent);

/// Steps of observer memory for late poses (ControllerSpec::observer_history)
/// beyond the largest extra delay of the agent's pose link: room for poses
/// that realtime delivers late on its own.
inline constexpr int kObserverMemorySteps = 16;

/// paper_cbar, raised where needed so that every
/// agent that reads i's prediction finds all the rows it looks up, and never
/// below zero. Uses the delays the controllers compensate. Where
/// network.impairments delay i's predictions to a reader by up to e steps,
/// or lose some, the rows reach e (+ config::kLossBridgeSteps) steps further, so
/// that a late or older prediction still covers what the reader looks up.
int prediction_extension(const config::Scenario& scenario, int agent);

/// One plan per agent, in scenario order. Throws std::invalid_argument if the
/// scenario is inconsistent (it is validated on load, so this is a bug guard).
std::vector<AgentPlan> plan_agents(const config::Scenario& scenario);

/// The plans as the closed-loop analysis wants them.
std::vector<control::LoopAgent> loop_agents(const std::vector<AgentPlan>& plans);

/// An order in which controllers can compute a step (zero-delay sources first).
std::vector<int> controller_order(const std::vector<AgentPlan>& plans);

}  // namespace smcpc::runtime
