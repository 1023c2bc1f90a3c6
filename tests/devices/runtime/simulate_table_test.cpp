// `smcpc simulate` with plant.model: table: LockstepSimulation runs the
// device models in process (no network) on the paper's formation experiment,
// and a layout the devices cannot use is refused with a clear message.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "scenarios.hpp"
#include "smcpc/config/load.hpp"
#include "smcpc/runtime/lockstep_simulation.hpp"
#include "smcpc/runtime/metrics.hpp"
#include "smcpc/transport/inprocess_bus.hpp"

namespace smcpc::runtime {
namespace {

const std::string kExperiment = SMCPC_SOURCE_DIR "/config/paper-experiment.yaml";

TEST(SimulateTable, PaperExperimentRunsOnTheTableInProcess) {
  // What `smcpc simulate config/paper-experiment.yaml --set plant.model=table` runs.
  const auto sc = config::load_scenario(kExperiment, {"plant.model=table"});
  ASSERT_EQ(sc.plant.model, config::PlantModel::table);
  const auto discrete_sc = config::load_scenario(kExperiment);
  transport::InProcessBus bus;
  LockstepSimulation sim(sc, bus);
  ASSERT_NE(sim.devices(), nullptr);
  sim.run();
  const auto& tr = sim.trajectory();
  ASSERT_EQ(tr.steps, 2400);
  for (std::size_t a = 0; a < 3; ++a) {
    for (Step k = 0; k < tr.steps; ++k) ASSERT_TRUE(tr.at(k, a).recorded) << "agent " << a;
    const auto id = static_cast<AgentId>(a);
    const auto& g = sim.devices()->actuator_gateway().counters(id);
    EXPECT_EQ(g.fail_safe_entries, 0u);
    EXPECT_EQ(g.rejected_total(), 0u);
    EXPECT_EQ(g.fresh_steps, 2399u) << "a = 1: every step but the first has its command";
    EXPECT_EQ(sim.devices()->sensor_gateway().counters(id).missing, 0u);
    EXPECT_EQ(sim.devices()->plant().counters(a).missing_steps, 0u);
  }

  // The formation holds, to the valves' resolution: the discrete model
  // holds it to 1e-3 (simulation_test.cpp); the minimum pulse leaves each
  // agent in a limit cycle of about 1.5e-3 m (closed_loop_udp_test.cpp), so
  // the formation error, a difference of two agents' errors, stays within
  // twice that (measured: 2.3e-3 m on y).
  const auto summary = summarize("paper-experiment-table", tr);
  for (int axis = 0; axis < 3; ++axis) {
    const double bound = axis < 2 ? 5e-3 : 0.06;  // [m], [rad]: twice the limit cycles
    const double e = summary.formation[static_cast<std::size_t>(axis)].steady_state;
    std::printf("paper experiment on the table: formation steady state axis %d: %.3g\n", axis, e);
    EXPECT_LT(e, bound) << "axis " << axis;
  }

  // And the table stays near the discrete model it stands in for.
  transport::InProcessBus bus2;
  LockstepSimulation discrete(discrete_sc, bus2);
  ASSERT_EQ(discrete.devices(), nullptr);
  discrete.run();
  double worst = 0.0;
  for (Step k = 0; k < tr.steps; ++k) {
    for (std::size_t a = 0; a < 3; ++a) {
      for (std::size_t axis = 0; axis < 2; ++axis) {
        worst = std::max(
            worst, std::abs(tr.at(k, a).state[axis] - discrete.trajectory().at(k, a).state[axis]));
      }
    }
  }
  std::printf("paper experiment, table vs discrete: largest position difference %.3g m\n", worst);
  // Measured 2.3e-3 m: the limit cycle above, nothing systematic.
  EXPECT_LT(worst, 1e-2);
}

TEST(SimulateTable, SameScenarioSameNumbers) {
  const control::AgentReference ref{control::StepRef{0.0, 0.5, 0.0}, control::ConstantRef{0.0},
                                    control::StepRef{0.0, 0.2, 1.0}};
  auto sc = smcpc::testing::single_abs(20.0, ref);
  sc.plant.disturbance.random_force = 0.002;
  sc.plant.disturbance.thrust_error = 0.05;
  sc.plant.vicon.noise = {0.001, 0.001, 0.002};
  sc.plant.vicon.dropout = 0.1;
  auto run = [&] {
    transport::InProcessBus bus;
    LockstepSimulation sim(sc, bus);
    sim.run();
    EXPECT_GT(sim.devices()->sensor_gateway().counters(0).missing, 0u) << "dropouts happen";
    return sim.trajectory();
  };
  const auto a = run();
  const auto b = run();
  for (Step k = 0; k < a.steps; ++k) {
    ASSERT_EQ(a.at(k, 0).state, b.at(k, 0).state) << "step " << k;
  }
}

TEST(SimulateTable, InvalidThrusterLayoutIsRefusedWithAClearMessage) {
  auto sc = smcpc::testing::single_abs(1.0, {});
  // All four valves push along +X_b: no wrench along -X_b can be made.
  for (int i = 0; i < 4; ++i) {
    config::ThrusterConfig t;
    t.position = {0.0, i < 2 ? 0.15 : -0.15};
    t.direction = {1.0, 0.0};
    sc.plant.thrusters.push_back(t);
  }
  transport::InProcessBus bus;
  try {
    LockstepSimulation sim(sc, bus);
    ADD_FAILURE() << "the layout was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scenario 'single-abs (built in code)': plant.thrusters"),
              std::string::npos)
        << what;
  }
  // With model discrete the thrusters are not used, and not checked.
  sc.plant.model = config::PlantModel::discrete;
  EXPECT_NO_THROW(LockstepSimulation(sc, bus));
}

TEST(SimulateTable, BadDisturbanceNamesTheAgent) {
  auto sc = smcpc::testing::single_abs(1.0, {});
  sc.plant.disturbance.random_force = -1.0;
  transport::InProcessBus bus;
  try {
    LockstepSimulation sim(sc, bus);
    ADD_FAILURE() << "a negative random force was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("agent 'abs1': plant.disturbance: "), std::string::npos) << what;
    EXPECT_NE(what.find("random_force_sigma -1"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace smcpc::runtime
