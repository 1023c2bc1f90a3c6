#pragma once
// Hosts one agent's controller on a bus: pose samples pass through the sensor
// delay line (s_i), neighbour predictions through one delay line per
// neighbour (c_ij); step(k) runs the control core on what is released by k
// and publishes the command sequence (for the actuator) and the predicted
// outputs (for the neighbours).

#include <optional>
#include <vector>

#include "smcpc/control/controller.hpp"
#include "smcpc/runtime/agent_plan.hpp"
#include "smcpc/runtime/bus.hpp"
#include "smcpc/runtime/delay_line.hpp"

namespace smcpc::runtime {

class ControllerComponent {
 public:
  ControllerComponent(const AgentPlan& plan, Bus& bus);
  ControllerComponent(const ControllerComponent&) = delete;
  ControllerComponent& operator=(const ControllerComponent&) = delete;

  /// Computes step k and publishes its command and prediction.
  control::StepStatus step(Step k);

  AgentId agent() const { return static_cast<AgentId>(plan_.index); }
  const control::AgentController& core() const { return core_; }

 private:
  void on_pose(const PoseSample& p);
  void on_prediction(const PredictionSample& p);

  AgentPlan plan_;
  Bus& bus_;
  control::AgentController core_;
  DelayLine<PoseSample> sensor_line_;
  std::vector<DelayLine<PredictionSample>> neighbor_lines_;
  std::vector<std::optional<PredictionSample>> latest_;  // newest released, per neighbour
  std::vector<control::NeighborPrediction> views_;
  control::Vector3 measured_;  // newest released pose; the rest pose before any arrives
  CommandSample command_;
  PredictionSample prediction_;
};

}  // namespace smcpc::runtime
