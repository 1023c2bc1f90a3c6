// The shipped scenarios load with the expected typed values; the derived
// accessors; per-agent controller merging; the error format.

#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "smcpc/config/load.hpp"

namespace smcpc::config {
namespace {

const std::string kConfigDir = SMCPC_CONFIG_DIR;

// A small valid scenario the tests below vary.
const std::string kBase = R"(timing: {duration: 10}
clouds:
  - {name: a, intra_delay: 1, agents: [abs1, abs2]}
  - {name: b, intra_delay: 2, agents: [abs3]}
links:
  - {clouds: [b, a], delay: 4}
controller:
  horizon: {Nu: 2, Ny: 3}
  observer: {kind: poles, poles: [0.4, 0.6]}
agents:
  - {name: abs1, mass: 1, inertia: 1, sensor_delay: 0, actuator_delay: 1, neighbors: [abs2, abs3],
     controller: {horizon: {Ny: 5}, observer: {poles: [0.1, 0.2]}, prediction: true}}
  - {name: abs2, mass: 1, inertia: 1, sensor_delay: 0, actuator_delay: 1, neighbors: [abs1]}
  - {name: abs3, mass: 1, inertia: 1, sensor_delay: 0, actuator_delay: 1, neighbors: [abs1]}
)";

TEST(LoadScenario, PaperExperiment) {
  const std::string path = kConfigDir + "/paper-experiment.yaml";
  const Scenario s = load_scenario(path);
  EXPECT_EQ(s.name, "paper-experiment");
  EXPECT_EQ(s.source, path);
  EXPECT_DOUBLE_EQ(s.timing.sample_time, 0.2);
  EXPECT_DOUBLE_EQ(s.timing.duration, 480.0);
  EXPECT_EQ(s.timing.steps(), 2400);
  EXPECT_EQ(s.timing.clock, Clock::lockstep);
  EXPECT_EQ(s.transport.vendor, "inprocess");
  EXPECT_EQ(s.transport.domain_id, 0);
  ASSERT_EQ(s.clouds.size(), 2U);
  EXPECT_EQ(s.clouds[0].name, "cloud-a");
  EXPECT_EQ(s.clouds[0].agents, (std::vector<std::string>{"abs1", "abs2"}));
  ASSERT_EQ(s.links.size(), 1U);
  EXPECT_EQ(s.links[0].delay, 3);
  ASSERT_EQ(s.agents.size(), 3U);

  const Agent& abs1 = s.agents[0];
  EXPECT_EQ(abs1.name, "abs1");
  EXPECT_DOUBLE_EQ(abs1.mass, 19.5);
  EXPECT_DOUBLE_EQ(abs1.inertia, 0.198);
  EXPECT_EQ(abs1.sensor_delay, 1);
  EXPECT_EQ(abs1.actuator_delay, 1);
  EXPECT_DOUBLE_EQ(abs1.initial.x, 0.7);
  EXPECT_DOUBLE_EQ(abs1.initial.phi, 0.0942477796076938);
  const auto* ramp = std::get_if<control::RampRef>(&abs1.reference[0]);
  ASSERT_NE(ramp, nullptr);
  EXPECT_DOUBLE_EQ(ramp->start, 0.8);
  EXPECT_DOUBLE_EQ(ramp->rate, -0.007);
  EXPECT_DOUBLE_EQ(ramp->until, 430.0);
  const auto* y = std::get_if<control::ConstantRef>(&abs1.reference[1]);
  ASSERT_NE(y, nullptr);
  EXPECT_DOUBLE_EQ(y->value, 1.25);

  const ControllerConfig& c = s.agents[2].controller;
  EXPECT_DOUBLE_EQ(c.q[2], 0.3);
  EXPECT_DOUBLE_EQ(c.c[0], 0.15);
  EXPECT_DOUBLE_EQ(c.eps[2], 0.01);
  EXPECT_FALSE(c.zeta.has_value());
  EXPECT_EQ(c.Nu, 2);
  EXPECT_EQ(c.Ny, 3);
  EXPECT_DOUBLE_EQ(c.W_neighbor[1], 20.0);
  EXPECT_EQ(c.observer.kind, ObserverKind::kalman);
  EXPECT_DOUBLE_EQ(c.observer.process_noise[2], 0.002);
  EXPECT_DOUBLE_EQ(c.observer.measurement_noise[0], 0.001);
  EXPECT_TRUE(c.prediction);
  EXPECT_TRUE(c.cooperation);
  EXPECT_FALSE(c.saturation);

  for (int i = 0; i < 3; ++i) {
    for (const int j : s.neighbor_indices(i)) {
      EXPECT_EQ(s.controller_delay(i, j), 3) << i << " -> " << j;
    }
  }
  EXPECT_EQ(s.neighbor_indices(0), (std::vector<int>{1, 2}));
  EXPECT_EQ(s.cloud_of(2), 1);
  EXPECT_EQ(s.agent_index("abs3"), 2);
  EXPECT_EQ(s.agent_index("abs9"), -1);
}

TEST(LoadScenario, PaperSimulation) {
  const Scenario s = load_scenario(kConfigDir + "/paper-simulation.yaml");
  EXPECT_EQ(s.name, "paper-simulation");
  EXPECT_EQ(s.timing.steps(), 300);
  ASSERT_EQ(s.agents.size(), 3U);
  const auto* step = std::get_if<control::StepRef>(&s.agents[1].reference[0]);
  ASSERT_NE(step, nullptr);
  EXPECT_DOUBLE_EQ(step->before, 0.0);
  EXPECT_DOUBLE_EQ(step->after, 1.0);
  EXPECT_DOUBLE_EQ(step->at, 0.0);
  EXPECT_DOUBLE_EQ(s.agents[1].initial.y, 1.1);
  // The file has no observer section: the defaults of scenario.hpp apply.
  EXPECT_EQ(s.agents[0].controller.observer.kind, ObserverKind::kalman);
  for (int i = 0; i < 3; ++i) {
    for (const int j : s.neighbor_indices(i)) {
      EXPECT_EQ(s.controller_delay(i, j), 3);
    }
  }
}

TEST(LoadScenario, DefaultsWhereTheFileIsSilent) {
  const Scenario s = load_scenario_from_string(
      "timing: {duration: 1}\n"
      "clouds: [{name: a, intra_delay: 0, agents: [solo]}]\n"
      "agents: [{name: solo, mass: 2, inertia: 3, sensor_delay: 0, actuator_delay: 0}]\n",
      "/some/dir/lonely.yaml");
  EXPECT_EQ(s.name, "lonely");
  EXPECT_DOUBLE_EQ(s.timing.sample_time, 0.2);
  EXPECT_EQ(s.timing.steps(), 5);
  EXPECT_EQ(s.transport.vendor, "inprocess");
  EXPECT_TRUE(s.links.empty());
  const Agent& a = s.agents[0];
  EXPECT_TRUE(a.neighbors.empty());
  EXPECT_DOUBLE_EQ(a.initial.x, 0.0);
  for (const auto& axis : a.reference) {
    const auto* constant = std::get_if<control::ConstantRef>(&axis);
    ASSERT_NE(constant, nullptr);
    EXPECT_DOUBLE_EQ(constant->value, 0.0);
  }
  EXPECT_EQ(a.controller.Ny, ControllerConfig{}.Ny);
  EXPECT_DOUBLE_EQ(a.controller.W_neighbor[0], ControllerConfig{}.W_neighbor[0]);
}

TEST(LoadScenario, ReferenceShapesAndTheirDefaults) {
  const Scenario s = load_scenario_from_string(
      "timing: {duration: 1}\n"
      "clouds: [{name: a, intra_delay: 0, agents: [solo]}]\n"
      "agents:\n"
      "  - name: solo\n"
      "    mass: 2\n"
      "    inertia: 3\n"
      "    sensor_delay: 0\n"
      "    actuator_delay: 0\n"
      "    reference:\n"
      "      x: {sine: {amplitude: 0.5, period: 20}}\n"
      "      y: {ramp: {rate: 0.1, until: 5}}\n"
      "      phi: {step: {after: 1.5, at: 2}}\n",
      "shapes.yaml");
  const auto& ref = s.agents[0].reference;
  const auto& sine = std::get<control::SineRef>(ref[0]);
  EXPECT_DOUBLE_EQ(sine.offset, 0.0);
  EXPECT_DOUBLE_EQ(sine.amplitude, 0.5);
  EXPECT_DOUBLE_EQ(sine.period, 20.0);
  EXPECT_DOUBLE_EQ(sine.phase, 0.0);
  const auto& ramp = std::get<control::RampRef>(ref[1]);
  EXPECT_DOUBLE_EQ(ramp.start, 0.0);
  EXPECT_DOUBLE_EQ(ramp.rate, 0.1);
  const auto& step = std::get<control::StepRef>(ref[2]);
  EXPECT_DOUBLE_EQ(step.before, 0.0);
  EXPECT_DOUBLE_EQ(step.after, 1.5);
  EXPECT_DOUBLE_EQ(step.at, 2.0);
}

TEST(LoadScenario, PerAgentControllerMergesKeyByKey) {
  const Scenario s = load_scenario_from_string(kBase, "base.yaml");
  const ControllerConfig& merged = s.agents[0].controller;
  EXPECT_EQ(merged.Ny, 5);
  EXPECT_EQ(merged.Nu, 2);  // from the defaults' horizon, not reset by the agent's horizon map
  EXPECT_EQ(merged.observer.kind, ObserverKind::poles);  // kept: the agent set only poles
  EXPECT_DOUBLE_EQ(merged.observer.poles[0], 0.1);
  const ControllerConfig& plain = s.agents[1].controller;
  EXPECT_EQ(plain.Ny, 3);
  EXPECT_DOUBLE_EQ(plain.observer.poles[1], 0.6);
}

TEST(LoadScenario, ControllerDelayUsesTheSharedCloudOrTheLink) {
  const Scenario s = load_scenario_from_string(kBase, "base.yaml");
  EXPECT_EQ(s.controller_delay(0, 1), 1);  // both on a
  EXPECT_EQ(s.controller_delay(0, 2), 4);  // a-b link, written as [b, a]
  EXPECT_EQ(s.controller_delay(2, 0), 4);
}

TEST(LoadScenario, ZetaListAndExplicitSettings) {
  const Scenario s = load_scenario_from_string(
      kBase, "base.yaml",
      {"controller.zeta=[0.1, 0.2, 0.3]", "transport.vendor=cyclonedds", "timing.clock=realtime"});
  ASSERT_TRUE(s.agents[0].controller.zeta.has_value());
  EXPECT_DOUBLE_EQ((*s.agents[0].controller.zeta)[2], 0.3);
  EXPECT_EQ(s.transport.vendor, "cyclonedds");
  EXPECT_EQ(s.timing.clock, Clock::realtime);
}

TEST(LoadScenario, ZeroDelayLoopsAreFoundThroughLinksAndOneWayChainsPass) {
  const std::string yaml = R"(timing: {duration: 1}
clouds:
  - {name: a, intra_delay: 0, agents: [p, q]}
  - {name: b, intra_delay: 5, agents: [r]}
links: [{clouds: [a, b], delay: 0}]
agents:
  - {name: p, mass: 1, inertia: 1, sensor_delay: 0, actuator_delay: 0, neighbors: [q]}
  - {name: q, mass: 1, inertia: 1, sensor_delay: 0, actuator_delay: 0, neighbors: [r]}
  - {name: r, mass: 1, inertia: 1, sensor_delay: 0, actuator_delay: 0, neighbors: [p]}
)";
  try {
    load_scenario_from_string(yaml, "loop.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1U) << e.what();
    EXPECT_NE(e.diagnostics()[0].message.find("zero-delay loop p -> q -> r -> p"),
              std::string::npos);
    EXPECT_EQ(e.diagnostics()[0].mark.line, 3);  // the first edge's delay: cloud a's intra_delay
  }
  // Cutting the loop anywhere makes it a chain that can be computed in order.
  EXPECT_NO_THROW(load_scenario_from_string(yaml, "chain.yaml", {"agents.r.neighbors=[]"}));
  EXPECT_NO_THROW(load_scenario_from_string(yaml, "delayed.yaml", {"links.0.delay=1"}));
}

TEST(LoadScenario, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/dir/scenario.yaml";
  try {
    load_scenario(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1U);
    EXPECT_EQ(e.diagnostics()[0].mark.source, path);
    EXPECT_EQ(e.diagnostics()[0].mark.line, 0);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST(LoadScenario, ReportsEveryProblemNotJustTheFirst) {
  try {
    load_scenario_from_string(
        "timing: {duration: -1, samples_time: 0.2}\n"
        "clouds: [{name: a, intra_delay: 1.5, agents: [x]}]\n"
        "agents: [{name: x, mass: 0, inertia: 1, sensor_delay: 0, actuator_delay: 0}]\n",
        "many.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.diagnostics().size(), 4U) << e.what();
  }
}

TEST(FormatDiagnostic, SourceLineColumnMessage) {
  EXPECT_EQ(format_diagnostic({{"f.yaml", 3, 7}, "expected a number"}),
            "f.yaml: line 3, column 7: expected a number");
  const ConfigError e({{{"f.yaml", 3, 7}, "one"}, {{"--set a=b", 1, 1}, "two"}});
  EXPECT_STREQ(e.what(), "f.yaml: line 3, column 7: one\n--set a=b: line 1, column 1: two");
}

}  // namespace
}  // namespace smcpc::config
