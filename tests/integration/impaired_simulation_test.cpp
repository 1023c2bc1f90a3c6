// The paper's experiment on an impaired network (network.impairments), in
// process: no impairment leaves the run as it was, the same seed gives the
// same run and another seed another, losing every prediction is exactly
// cooperation off, and SMCPC holds the formation under 20 % loss with up to
// two steps of extra delay on every flow; late commands are harmless only
// with controller.command_tail: hold.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "smcpc/config/load.hpp"
#include "smcpc/runtime/lockstep_simulation.hpp"
#include "smcpc/runtime/metrics.hpp"
#include "smcpc/transport/inprocess_bus.hpp"

namespace smcpc {
namespace {

const std::string kExperiment = SMCPC_SOURCE_DIR "/config/paper-experiment.yaml";

std::string experiment_text() {
  std::ifstream in(kExperiment);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

config::Scenario experiment(const std::string& network, const std::vector<std::string>& sets = {}) {
  return config::load_scenario_from_string(experiment_text() + network, kExperiment, sets);
}

runtime::Trajectory simulate(const config::Scenario& sc) {
  transport::InProcessBus bus;
  runtime::LockstepSimulation sim(sc, bus);
  sim.run();
  return sim.trajectory();
}

// Bit for bit: every state, reference and input of every row.
bool same(const runtime::Trajectory& a, const runtime::Trajectory& b) {
  if (a.rows.size() != b.rows.size()) return false;
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    if (a.rows[r].state != b.rows[r].state || a.rows[r].input != b.rows[r].input) return false;
  }
  return true;
}

// The case: 20 % loss and up to two steps of extra delay on every flow.
const std::string kLossy =
    "network:\n  seed: 3\n  impairments:\n    - {loss: 0.2, extra_delay: [0, 2]}\n";

TEST(ImpairedSimulation, AnEmptyListIsThePerfectNetwork) {
  const auto perfect = simulate(experiment("", {"timing.duration=60"}));
  EXPECT_TRUE(
      same(simulate(experiment("network: {seed: 9, impairments: []}\n", {"timing.duration=60"})),
           perfect));
  // An entry that does nothing is no entry.
  EXPECT_TRUE(
      same(simulate(experiment("network: {impairments: [{loss: 0}]}\n", {"timing.duration=60"})),
           perfect));
}

TEST(ImpairedSimulation, TheSeedDecides) {
  const auto a = simulate(experiment(kLossy, {"timing.duration=60"}));
  const auto again = simulate(experiment(kLossy, {"timing.duration=60"}));
  const auto other = simulate(experiment(kLossy, {"timing.duration=60", "network.seed=4"}));
  const auto perfect = simulate(experiment("", {"timing.duration=60"}));
  EXPECT_TRUE(same(a, again));
  EXPECT_FALSE(same(a, other));
  EXPECT_FALSE(same(a, perfect));
}

TEST(ImpairedSimulation, LosingEveryPredictionIsCooperationOff) {
  const auto lost = simulate(experiment("network: {impairments: [{flow: prediction, loss: 1}]}\n",
                                        {"timing.duration=120"}));
  const auto off =
      simulate(experiment("", {"timing.duration=120", "controller.cooperation=false"}));
  const auto on = simulate(experiment("", {"timing.duration=120"}));
  EXPECT_TRUE(same(lost, off));
  EXPECT_FALSE(same(lost, on));
}

TEST(ImpairedSimulation, TheFormationHoldsUnderLossAndDelay) {
  const auto sc = experiment(kLossy);
  const auto tr = simulate(sc);
  const auto summary = runtime::summarize("lossy", tr);
  for (int axis = 0; axis < 2; ++axis) {
    const auto& f = summary.formation[static_cast<size_t>(axis)];
    EXPECT_FALSE(std::isnan(f.settle_coarse_s)) << "axis " << axis;  // settles below 5 cm
    EXPECT_LT(f.steady_state, 0.05) << "axis " << axis;
  }
  for (const auto& a : summary.agents) {
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_TRUE(std::isfinite(a.axes[static_cast<size_t>(axis)].peak)) << a.name;
      EXPECT_LT(a.axes[static_cast<size_t>(axis)].steady_state, 0.05) << a.name << " " << axis;
    }
  }
}

// Every command one step late: the actuator applies the second element of
// each sequence. With the default hold that is the first one again; with
// the predicted tail it carries the switching term with the other sign.
TEST(ImpairedSimulation, LateCommandsNeedTheHeldTail) {
  const std::string late = "network: {impairments: [{flow: command, extra_delay: [1, 1]}]}\n";
  const auto hold = runtime::summarize("hold", simulate(experiment(late)));
  const auto predicted = runtime::summarize(
      "predicted", simulate(experiment(late, {"controller.command_tail=predicted"})));
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_LT(hold.agents[0].axes[static_cast<size_t>(axis)].steady_state, 0.05) << axis;
    EXPECT_GT(predicted.agents[0].axes[static_cast<size_t>(axis)].steady_state, 0.5) << axis;
  }
  // On a perfect network the tail is never applied: the same run either way.
  EXPECT_TRUE(
      same(simulate(experiment("", {"timing.duration=60"})),
           simulate(experiment("", {"timing.duration=60", "controller.command_tail=predicted"}))));
}

// explain models a pose held e steps late on every link as a sensor delay of
// s + e compensated (docs/network.md#explain): the observer's re-run from the
// late pose is that controller. Checked on the closed loop: the two runs
// agree to rounding.
TEST(ImpairedSimulation, AConstantPoseDelayIsALongerSensorDelay) {
  const auto late = simulate(experiment(
      "network: {impairments: [{flow: pose, extra_delay: [1, 1]}]}\n", {"timing.duration=120"}));
  std::vector<std::string> longer{"timing.duration=120"};
  const auto base = experiment("", {"timing.duration=120"});
  for (std::size_t i = 0; i < base.agents.size(); ++i) {
    longer.push_back("agents." + base.agents[i].name +
                     ".sensor_delay=" + std::to_string(base.agents[i].sensor_delay + 1));
  }
  const auto delayed = simulate(experiment("", longer));
  ASSERT_EQ(late.rows.size(), delayed.rows.size());
  double worst = 0.0;
  for (std::size_t r = 0; r < late.rows.size(); ++r) {
    for (std::size_t c = 0; c < 6; ++c) {
      worst = std::max(worst, std::abs(late.rows[r].state[c] - delayed.rows[r].state[c]));
    }
  }
  EXPECT_LT(worst, 1e-9);
  // And it is not the perfect network's run.
  EXPECT_FALSE(same(late, simulate(base)));
}

}  // namespace
}  // namespace smcpc
