#pragma once
// Hosts one agent's controller on a bus: pose samples pass through the sensor
// delay line (s_i), neighbour predictions through one delay line per
// neighbour (c_ij); step(k) runs the control core on what is released by k
// and publishes the command sequence (for the actuator) and the predicted
// outputs (for the neighbours). network.impairments act on arrival
// (impairment.hpp): a lost sample is dropped and counted, a late one is
// pushed e steps further down its delay line.
//
// The command published at step k is U-hat oldest first from step k + a_i.
// An actuator applies its first element when the command is fresh, and its
// element for the step while newer ones are late or lost (eq. 26). With
// controller.command_tail: hold (the default) every later element is the
// first one again, a zero-order hold: U-hat's own later elements carry the
// switching term with alternating signs (S_gn), and applied they drive the
// agent off its reference (docs/network.md measures it). On a network that
// delivers every command on time only the first element is ever applied, so
// the choice changes nothing there.
//
// Restarted mid-run (its first step k0 > 0: a cloud node that died and came
// back in realtime), the controller does not start from the rest pose. It
// waits, publishing nothing (the actuator stays fail-safe, the neighbours
// see it silent), until it holds the poses of two consecutive steps m - 1,
// m with m = k - s_i, and starts its observer there: position y(m),
// velocity (y(m) - y(m-1)) / T, and zero past inputs, which is what the
// valves applied while the actuator was fail-safe. So it takes over without
// a kick (bumpless); docs/network.md.
//
// What the controller does with what actually arrives (docs/network.md):
// - Pose. Of the poses released by k, those newer than the newest one used
//   are taken in step order (an older one is ignored). The pose of k - s_i
//   itself is the measurement of this step. A late one (older than k - s_i)
//   goes to the observer's memory, which re-runs from its step
//   (observer_history.hpp). When the pose of k - s_i is not there, the
//   observer's own prediction C x-hat(k-s|k-s-1) stands in for it: the
//   estimate runs on the model and the inputs applied, never on a stale pose.
// - Neighbour prediction. The newest one released is used (an older one
//   arriving after it is ignored) while its rows cover k+a+1 ... k+a+N_y and
//   it is at most plan.neighbor_timeout steps older than the one due
//   (k - c_ij). Otherwise the neighbour is silent: out of the cooperative
//   term (W_ij = 0, NeighborPrediction::silent) until a usable one arrives.
//   Before its first prediction is due (k < c_ij) it is not silent, only
//   waiting (C-hat = 0, the start-up rule). Both transitions are logged with
//   agent, neighbour and step.

#include <optional>
#include <vector>

#include "smcpc/control/controller.hpp"
#include "smcpc/runtime/agent_plan.hpp"
#include "smcpc/runtime/contract.hpp"
#include "smcpc/runtime/delay_line.hpp"

namespace smcpc::runtime {

class ControllerComponent {
 public:
  ControllerComponent(const AgentPlan& plan, Bus& bus);
  ControllerComponent(const ControllerComponent&) = delete;
  ControllerComponent& operator=(const ControllerComponent&) = delete;

  /// Computes step k and publishes its command and prediction.
  control::StepStatus step(Step k);

  /// Lockstep: the step of the pose that step k will use as its newest
  /// (not lost, released by k, newer than the one used), if there is one.
  std::optional<Step> pose_due(Step k);
  /// Lockstep: the same for neighbour n's prediction (plan.neighbors order).
  std::optional<Step> prediction_due(Step k, std::size_t n);

  AgentId agent() const { return static_cast<AgentId>(plan_.index); }
  /// Steps whose pose of k - s_i had not arrived (the observer predicted it).
  long measurements_missing() const { return measurements_missing_; }
  /// Late poses the observer took in (re-running from their step).
  long measurements_revised() const { return measurements_revised_; }
  /// Late poses older than the observer's memory, or older than one used.
  long measurements_ignored() const { return measurements_ignored_; }
  /// Samples network.impairments lost on the way in.
  long poses_lost() const { return poses_lost_; }
  long predictions_lost() const { return predictions_lost_; }
  /// Times a neighbour dropped out of the cooperative term.
  long neighbor_dropouts() const { return neighbor_dropouts_; }
  /// Steps it waited for two consecutive poses after a start mid-run.
  long warm_up_steps() const { return warm_up_steps_; }
  const control::AgentController& core() const { return core_; }

 private:
  void on_pose(const PoseSample& p);
  void on_prediction(const PredictionSample& p);
  bool take_poses(Step k);  // true: the pose of k - s_i is there
  bool warm_start(Step k);  // started mid-run: true once the observer could start
  void update_neighbor(Step k, std::size_t n);

  AgentPlan plan_;
  Bus& bus_;
  control::AgentController core_;
  DelayLine<PoseSample> sensor_line_;
  std::vector<PoseSample> released_;  // poses released by this step, newer than used
  std::vector<DelayLine<PredictionSample>> neighbor_lines_;
  std::vector<std::optional<PredictionSample>> latest_;  // newest released, per neighbour
  std::vector<control::NeighborPrediction> views_;
  control::Vector3 measured_;  // newest pose used; the rest pose before any arrives
  Step measured_step_ = -1;    // its step
  std::vector<bool> silent_;   // per neighbour: out of the cooperative term
  long measurements_missing_ = 0;
  long measurements_revised_ = 0;
  long measurements_ignored_ = 0;
  long poses_lost_ = 0;
  long predictions_lost_ = 0;
  long neighbor_dropouts_ = 0;
  long warm_up_steps_ = 0;
  Step first_step_ = -1;   // the first step run
  bool warming_ = false;   // started mid-run, observer not started yet
  Step before_step_ = -1;  // the pose before the newest one used, while warming
  control::Vector3 before_;
  CommandSample command_;
  PredictionSample prediction_;
};

}  // namespace smcpc::runtime
