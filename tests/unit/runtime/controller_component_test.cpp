// ControllerComponent with missing inputs: a lost pose is replaced by the
// observer's prediction of it, and a neighbour that goes silent drops out of
// the cooperative term and comes back.
#include "smcpc/runtime/controller_component.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <fstream>
#include <sstream>

#include "smcpc/bus/forwarding_bus.hpp"
#include "smcpc/config/load.hpp"
#include "smcpc/transport/inprocess_bus.hpp"

namespace smcpc::runtime {
namespace {

std::vector<AgentPlan> paper_plans() {
  return plan_agents(
      config::load_scenario(std::string(SMCPC_SOURCE_DIR) + "/config/paper-experiment.yaml"));
}

// Drops the predictions of one agent for a range of steps (a silent link).
class SilencingBus final : public ForwardingBus {
 public:
  SilencingBus(Bus& inner, AgentId agent, Step from, Step to)
      : ForwardingBus(inner), agent_(agent), from_(from), to_(to) {}
  using ForwardingBus::publish;
  void publish(const PredictionSample& s) override {
    if (s.agent == agent_ && s.step >= from_ && s.step < to_) return;
    ForwardingBus::publish(s);
  }

 private:
  AgentId agent_;
  Step from_, to_;
};

TEST(ControllerComponent, ALostPoseIsTheObserversPredictionOfIt) {
  auto plan = paper_plans()[0];
  plan.controller.cooperation = false;  // alone on the bus
  plan.neighbors.clear();
  plan.controller.neighbors.clear();
  transport::InProcessBus bus;
  ControllerComponent component(plan, bus);
  control::AgentController reference(plan.controller);
  reference.reset(plan.initial);
  const Step lost = 12;
  auto pose = [](Step k) {
    return control::Vector3{0.7 + 0.001 * static_cast<double>(k),
                            2.0 - 0.002 * static_cast<double>(k), 0.09};
  };
  for (Step k = 0; k < 30; ++k) {
    if (k != lost) {
      const auto p = pose(k);
      bus.publish(PoseSample{0, k, p[0], p[1], p[2]});
    }
    component.step(k);
    const Step m = k - plan.s;  // the measurement step k uses
    control::Vector3 y = plan.initial;
    if (m >= 0)
      y = m == lost ? control::Vector3(plan.controller.model.C * reference.observer_state())
                    : pose(m);
    static_cast<void>(reference.step(k, y, {}));  // compared through u_hat() below
    ASSERT_EQ(component.core().u_hat(), reference.u_hat()) << "step " << k;
  }
  EXPECT_EQ(component.measurements_missing(), 1);
}

TEST(ControllerComponent, ASilentNeighbourDropsOutAndComesBack) {
  const auto plans = paper_plans();
  transport::InProcessBus inner;
  // abs2 (agent 1) says nothing for its steps 10 .. 29.
  SilencingBus bus(inner, 1, 10, 30);
  std::vector<std::unique_ptr<ControllerComponent>> all;
  for (const auto& p : plans) all.push_back(std::make_unique<ControllerComponent>(p, bus));
  const int c = plans[0].neighbors[0].delay;      // 3
  const int timeout = plans[0].neighbor_timeout;  // 5
  // abs2's newest is its prediction of step 9: rows up to 9 + a_2 + N_y + cbar_2.
  // abs1 reads rows up to k + a_1 + N_y, and drops abs2 at the first step
  // those are not covered, or when k - c - 9 > timeout, whichever comes first.
  const auto& sh1 = plans[0].controller.shape;
  const auto& sh2 = plans[1].controller.shape;
  const Step uncovered = 9 + sh2.a + sh2.Ny + sh2.cbar - sh1.a - sh1.Ny + 1;
  const Step drop = std::min<Step>(uncovered, 9 + c + timeout + 1);
  const Step back = 30 + c;  // its step 30 released at 30 + c
  ASSERT_GT(drop, 9 + c);    // the stale prediction was used for a while
  for (Step k = 0; k < 40; ++k) {
    for (int i = 0; i < 3; ++i)
      inner.publish(PoseSample{static_cast<AgentId>(i), k, 0.0, 0.0, 0.0});
    std::vector<control::StepStatus> st;
    for (auto& a : all) st.push_back(a->step(k));
    const long dropouts = all[0]->neighbor_dropouts();
    EXPECT_EQ(dropouts, k < drop ? 0 : 1) << "step " << k;
    // While abs2 is out, abs1 still cooperates with abs3 (C-hat != 0 once
    // both had predictions); before the drop it used abs2's stale rows.
    if (k >= drop && k < back) {
      EXPECT_EQ(st[0], control::StepStatus::ok) << "step " << k;
      EXPECT_GT(all[0]->core().cooperative_term().norm(), 0.0) << "step " << k;
    }
  }
  EXPECT_EQ(all[2]->neighbor_dropouts(), 1);  // abs3 lost abs2 too
  EXPECT_EQ(all[0]->predictions_lost(), 0);   // dropped before the bus: not the network's
  EXPECT_EQ(all[1]->neighbor_dropouts(), 0);  // abs2 heard everyone
}

// The paper's scenario with `network` appended.
std::vector<AgentPlan> impaired_plans(const std::string& network) {
  const std::string path = std::string(SMCPC_SOURCE_DIR) + "/config/paper-experiment.yaml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return plan_agents(config::load_scenario_from_string(text.str() + network, path));
}

// Every pose two steps late: each step runs without its measurement, and
// each late pose is taken into the observer's memory when it arrives.
TEST(ControllerComponent, LatePosesReviseTheObserver) {
  auto plan = impaired_plans("network: {impairments: [{flow: pose, extra_delay: [2, 2]}]}\n")[0];
  plan.controller.cooperation = false;
  plan.neighbors.clear();
  plan.controller.neighbors.clear();
  ASSERT_GE(plan.controller.observer_history, 2U);
  auto lost_plan = plan;
  lost_plan.pose_link = LinkImpairment();  // the same poses, never delivered
  transport::InProcessBus bus, silent_bus;
  ControllerComponent late(plan, bus);
  ControllerComponent lost(lost_plan, silent_bus);
  const Step steps = 30;
  for (Step k = 0; k < steps; ++k) {
    bus.publish(PoseSample{0, k, 0.7 + 0.001 * static_cast<double>(k), 2.0, 0.09});
    static_cast<void>(late.step(k));
    static_cast<void>(lost.step(k));
  }
  // Due from step s on; each arrives two steps after it is due.
  EXPECT_EQ(late.measurements_missing(), steps - plan.s);
  EXPECT_EQ(late.measurements_revised(), steps - plan.s - 2);
  EXPECT_EQ(late.measurements_ignored(), 0);
  EXPECT_NE(late.core().observer_state(), lost.core().observer_state());
  // The revised estimate sees the pose near where it is; the blind one
  // stays at the rest pose.
  EXPECT_NEAR(late.core().observer_state()[0], 0.7 + 0.001 * (steps - 1 - plan.s), 0.01);
}

// Lost samples are dropped at the receiver and counted there.
TEST(ControllerComponent, LostSamplesAreCounted) {
  const auto plans = impaired_plans(
      "network: {impairments: [{flow: pose, from: [abs1], loss: 1}, "
      "{flow: prediction, from: [abs2], to: [abs1], loss: 1}]}\n");
  transport::InProcessBus bus;
  std::vector<std::unique_ptr<ControllerComponent>> all;
  for (const auto& p : plans) all.push_back(std::make_unique<ControllerComponent>(p, bus));
  for (Step k = 0; k < 20; ++k) {
    for (int i = 0; i < 3; ++i) bus.publish(PoseSample{static_cast<AgentId>(i), k, 0.0, 0.0, 0.0});
    for (auto& a : all) static_cast<void>(a->step(k));
  }
  EXPECT_EQ(all[0]->poses_lost(), 20);
  EXPECT_EQ(all[0]->predictions_lost(), 20);  // abs2's, to abs1
  EXPECT_EQ(all[1]->poses_lost(), 0);
  EXPECT_EQ(all[2]->predictions_lost(), 0);   // abs3 hears abs2
  EXPECT_EQ(all[0]->neighbor_dropouts(), 1);  // abs2 never usable
  EXPECT_FALSE(all[0]->pose_due(19).has_value());
  EXPECT_EQ(all[1]->pose_due(20), 20 - plans[1].s);
}

// Started mid-run (a cloud node restarted in realtime), a controller waits
// for two consecutive poses, publishing nothing, and starts its observer on
// them instead of at the rest pose: no kick.
TEST(ControllerComponent, StartedMidRunWarmsUpOnTwoPoses) {
  auto plan = paper_plans()[0];
  plan.controller.cooperation = false;
  plan.neighbors.clear();
  plan.controller.neighbors.clear();
  transport::InProcessBus bus;
  long commands = 0;
  bus.subscribe(Handler<CommandSample>([&](const CommandSample&) { ++commands; }));
  ControllerComponent c(plan, bus);
  const double T = plan.controller.model.T;
  auto x_of = [](Step j) { return 1.5 + 0.01 * static_cast<double>(j); };  // 0.01 m per step
  const Step k0 = 50;
  // The sensor gateway lives on: only poses from step k0 - s + 1 on reach the new node.
  for (Step k = k0; k < k0 + 5; ++k) {
    bus.publish(PoseSample{0, k - plan.s, x_of(k - plan.s), 2.0, 0.0});
    static_cast<void>(c.step(k));
    if (k == k0) {
      EXPECT_EQ(commands, 0);  // one pose only: still waiting
      EXPECT_EQ(c.warm_up_steps(), 1);
    }
  }
  EXPECT_EQ(c.warm_up_steps(), 1);
  EXPECT_EQ(commands, 4);
  // The observer is where the agent is and moves as it does.
  const Step m = k0 + 4 - plan.s;  // the newest pose used
  EXPECT_NEAR(c.core().observer_state()[0], x_of(m + 1), 0.01);
  EXPECT_NEAR(c.core().observer_state()[3], 0.01 / T, 0.01);  // at rest it would be 0
  EXPECT_EQ(c.measurements_missing(), 0);
}

}  // namespace
}  // namespace smcpc::runtime
