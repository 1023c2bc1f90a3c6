#pragma once
// The plant as the exact discrete model of section 3.3 (x(k+1) = A x + B u),
// one per agent. It publishes the measured pose at the start of each step and,
// when the step's actuation has been applied, the true state and input.

#include <vector>

#include "smcpc/runtime/agent_plan.hpp"
#include "smcpc/runtime/bus.hpp"

namespace smcpc::runtime {

class DiscretePlant {
 public:
  DiscretePlant(const std::vector<AgentPlan>& plans, Bus& bus);
  DiscretePlant(const DiscretePlant&) = delete;
  DiscretePlant& operator=(const DiscretePlant&) = delete;

  /// Publishes y(k) of every agent.
  void publish_measurements(Step k);
  /// Publishes the truth of step k and advances every agent to k + 1 with the
  /// actuation received for step k (zero if none arrived).
  void advance(Step k);

 private:
  struct Body {
    control::AbsModel model;
    control::Vector6 x;
    control::Vector3 u;
    Step u_step = -1;
  };
  std::vector<Body> bodies_;
  Bus& bus_;
};

}  // namespace smcpc::runtime
