// --set overrides: they take effect, and problems they cause point at them.

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "smcpc/config/load.hpp"

namespace smcpc::config {
namespace {

const std::string kExperiment = std::string(SMCPC_CONFIG_DIR) + "/paper-experiment.yaml";

// The diagnostics of a load that must fail.
std::vector<Diagnostic> failure(const std::vector<std::string>& overrides) {
  try {
    load_scenario(kExperiment, overrides);
  } catch (const ConfigError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "expected ConfigError";
  return {};
}

// The single diagnostic, which must come from `argument`.
Diagnostic only_from(const std::vector<Diagnostic>& diagnostics, const std::string& argument) {
  EXPECT_EQ(diagnostics.size(), 1U);
  if (diagnostics.empty()) {
    return {};
  }
  EXPECT_EQ(diagnostics[0].mark.source, "--set " + argument);
  EXPECT_EQ(diagnostics[0].mark.line, 1);
  EXPECT_EQ(diagnostics[0].mark.column, 1);
  return diagnostics[0];
}

TEST(Overrides, HorizonNyTakesEffectForEveryAgent) {
  const Scenario s = load_scenario(kExperiment, {"controller.horizon.Ny=5"});
  for (const Agent& a : s.agents) {
    EXPECT_EQ(a.controller.Ny, 5);
    EXPECT_EQ(a.controller.Nu, 2);
  }
}

TEST(Overrides, AgentSelectedByName) {
  const Scenario s = load_scenario(kExperiment, {"agents.abs2.sensor_delay=2"});
  EXPECT_EQ(s.agents[1].sensor_delay, 2);
  EXPECT_EQ(s.agents[0].sensor_delay, 1);
}

TEST(Overrides, ElementSelectedByIndexListValueAndLaterWins) {
  const Scenario s = load_scenario(
      kExperiment, {"clouds.cloud-a.intra_delay=2", "links.0.delay=4", "controller.q=[0.1,0.1,0.1]",
                    "timing.duration=10", "timing.duration=20"});
  EXPECT_EQ(s.clouds[0].intra_delay, 2);
  EXPECT_EQ(s.links[0].delay, 4);
  EXPECT_DOUBLE_EQ(s.agents[2].controller.q[2], 0.1);
  EXPECT_EQ(s.timing.steps(), 100);
}

TEST(Overrides, PerAgentControllerKeyIsCreated) {
  const Scenario s = load_scenario(kExperiment, {"agents.abs3.controller.horizon.Ny=4"});
  EXPECT_EQ(s.agents[2].controller.Ny, 4);
  EXPECT_EQ(s.agents[2].controller.Nu, 2);
  EXPECT_EQ(s.agents[0].controller.Ny, 3);
}

TEST(Overrides, TypoInKeyGivesDidYouMeanFromTheOverride) {
  const std::string arg = "controller.horizon.Nyy=5";
  const Diagnostic d = only_from(failure({arg}), arg);
  EXPECT_NE(d.message.find("unknown key 'Nyy'"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("did you mean 'Ny'?"), std::string::npos) << d.message;
}

TEST(Overrides, TopLevelTypo) {
  const std::string arg = "timing.samples_time=0.1";
  const Diagnostic d = only_from(failure({arg}), arg);
  EXPECT_NE(d.message.find("did you mean 'sample_time'?"), std::string::npos) << d.message;
}

TEST(Overrides, UnknownAgentIsAnError) {
  const std::string arg = "agents.abs7.sensor_delay=2";
  const Diagnostic d = only_from(failure({arg}), arg);
  EXPECT_NE(d.message.find("no agent named 'abs7'"), std::string::npos) << d.message;
}

TEST(Overrides, WrongTypeValuePointsAtTheOverride) {
  const std::string arg = "agents.abs2.sensor_delay=1.5";
  const Diagnostic d = only_from(failure({arg}), arg);
  EXPECT_NE(d.message.find("expected a non-negative integer [steps]"), std::string::npos)
      << d.message;
  const std::string list_arg = "controller.q=[0.1,0.1]";
  const Diagnostic l = only_from(failure({list_arg}), list_arg);
  EXPECT_NE(l.message.find("expected a list of 3"), std::string::npos) << l.message;
}

TEST(Overrides, ProblemsInsideAReplacedSubtreePointAtTheOverride) {
  const std::string arg = "controller.horizon={Nu: 1, Ny: 0}";
  const Diagnostic d = only_from(failure({arg}), arg);
  EXPECT_NE(d.message.find("controller.horizon.Ny: expected an integer >= 1"), std::string::npos)
      << d.message;
}

TEST(Overrides, FileProblemsKeepTheFileAsSource) {
  // The override is fine; the consequence (qT >= 1 for the file's q) is at the file's q.
  const std::vector<Diagnostic> ds = failure({"timing.sample_time=4"});
  ASSERT_FALSE(ds.empty());
  bool found = false;
  for (const Diagnostic& d : ds) {
    if (d.message.find("1 - q T must be positive") != std::string::npos) {
      found = true;
      EXPECT_EQ(d.mark.source, kExperiment);
      EXPECT_EQ(d.mark.line, 15);
    }
  }
  EXPECT_TRUE(found);
}

TEST(Overrides, PlantAndDevicesScalarsTakeEffect) {
  const Scenario s = load_scenario(
      kExperiment,
      {"plant.model=table", "plant.substeps=25", "plant.disturbance.constant_force=[0.001, 0]",
       "plant.disturbance.constant_torque=-0.0005", "plant.disturbance.random_force=0.002",
       "plant.disturbance.thrust_error=0.05", "plant.disturbance.seed=7", "plant.vicon.rate=50",
       "plant.vicon.noise=[0.001, 0.001, 0.002]", "plant.vicon.dropout=0.1", "plant.vicon.seed=3",
       "devices.plant.host=10.0.0.2", "devices.plant.port=48000",
       "devices.sensor_gateway.host=10.0.0.3", "devices.sensor_gateway.port=48001",
       "devices.fail_safe_steps=5", "devices.resend_timeout=0.05", "agents.abs2.plant.mass=20.0",
       "agents.abs2.plant.inertia=0.2"});
  EXPECT_EQ(s.plant.model, PlantModel::table);
  EXPECT_EQ(s.plant.substeps, 25);
  EXPECT_EQ(s.plant.disturbance.constant_force, (std::array<double, 2>{0.001, 0.0}));
  EXPECT_EQ(s.plant.disturbance.constant_torque, -0.0005);
  EXPECT_EQ(s.plant.disturbance.random_force, 0.002);
  EXPECT_EQ(s.plant.disturbance.thrust_error, 0.05);
  EXPECT_EQ(s.plant.disturbance.seed, 7U);
  EXPECT_EQ(s.plant.vicon.rate, 50.0);
  EXPECT_EQ(s.plant.vicon.noise, (Vec3{0.001, 0.001, 0.002}));
  EXPECT_EQ(s.plant.vicon.dropout, 0.1);
  EXPECT_EQ(s.plant.vicon.seed, 3U);
  EXPECT_EQ(s.devices.plant.host, "10.0.0.2");
  EXPECT_EQ(s.devices.plant.port, 48000);
  EXPECT_EQ(s.devices.sensor_gateway.host, "10.0.0.3");
  EXPECT_EQ(s.devices.sensor_gateway.port, 48001);
  EXPECT_EQ(s.devices.fail_safe_steps, 5);
  EXPECT_EQ(s.devices.resend_timeout, 0.05);
  EXPECT_EQ(s.agents[1].plant.mass, 20.0);
  EXPECT_EQ(s.agents[1].plant.inertia, 0.2);
  EXPECT_FALSE(s.agents[0].plant.mass.has_value());
}

TEST(Overrides, ListsOfThrustersAndGatewaysAndTheirElements) {
  const std::string layout =
      "plant.thrusters=[{position: [0, -0.15], direction: [0, 1]}, "
      "{position: [0, -0.15], direction: [1, 0]}, {position: [0, -0.15], direction: [-1, 0]}, "
      "{position: [0, 0.15], direction: [0, -1]}]";
  const std::string gateways =
      "devices.actuator_gateways=[{name: gw-a, agents: [abs1, abs2]}, {name: gw-b, agents: "
      "[abs3]}]";
  const Scenario s = load_scenario(kExperiment, {layout, "plant.thrusters.2.force=0.3", gateways,
                                                 "devices.actuator_gateways.gw-b.name=gw-c"});
  ASSERT_EQ(s.plant.thrusters.size(), 4U);
  EXPECT_EQ(s.plant.thrusters[2].force, 0.3);
  EXPECT_EQ(s.plant.thrusters[1].force, 0.25);
  EXPECT_EQ(s.plant.thrusters[0].mark.source, "--set " + layout);
  ASSERT_EQ(s.devices.actuator_gateways.size(), 2U);
  EXPECT_EQ(s.devices.actuator_gateways[1].name, "gw-c");
  EXPECT_EQ(s.devices.actuator_gateways[1].agents, (std::vector<std::string>{"abs3"}));
}

TEST(Overrides, PlantAndDevicesProblemsPointAtTheOverride) {
  const struct {
    std::string argument;
    std::string message;
  } cases[] = {
      {"plant.modle=table", "unknown key 'modle' in plant (did you mean 'model'?)"},
      {"plant.model=tabel",
       "plant.model: expected one of: discrete, table; got 'tabel' (did you "
       "mean 'table'?)"},
      {"plant.substeps=9", "plant.substeps: expected an integer >= 10, got '9'"},
      {"plant.vicon.dropout=1", "plant.vicon.dropout: expected a probability in [0, 1), got '1'"},
      {"plant.vicon.dropout=-0.1",
       "plant.vicon.dropout: expected a probability in [0, 1), got '-0.1'"},
      {"plant.vicon.rate=.nan", "plant.vicon.rate: expected a finite number, got '.nan'"},
      {"plant.vicon.noise=[0, 0]", "plant.vicon.noise: expected a list of 3 non-negative numbers"},
      {"plant.disturbance.random_force=-1",
       "plant.disturbance.random_force: expected a "
       "non-negative number [N], got '-1'"},
      {"plant.disturbance.thrust_error=-0.01",
       "plant.disturbance.thrust_error: expected a non-negative number, got '-0.01'"},
      {"plant.disturbance.constant_torque=-.inf",
       "plant.disturbance.constant_torque: expected a finite number, got '-.inf'"},
      {"devices.plant.port=0", "devices.plant.port: expected an integer in 1..65535, got '0'"},
      {"devices.plant.port=47100.5", "devices.plant.port: expected an integer in 1..65535"},
      {"devices.plant.host=localhost",
       "devices.plant.host: expected an IPv4 address as a dotted quad (such as 127.0.0.1), got "
       "'localhost'"},
      {"devices.fail_safe_steps=0", "devices.fail_safe_steps: expected an integer >= 1, got '0'"},
      {"devices.resend_timeout=0",
       "devices.resend_timeout: expected a positive number [s], got '0'"},
      {"agents.abs1.plant.inertia=-0.2",
       "agents.abs1.plant.inertia: expected a positive number [kg m^2], got '-0.2'"},
      {"agents.abs1.plant={mass: 20, intertia: 0.2}",
       "unknown key 'intertia' in agents.abs1.plant (did you mean 'inertia'?)"},
      {"devices.sensor_gateway.port=47100",
       "devices.sensor_gateway.port: port 47100 is also the default devices.plant.port on the "
       "same host 127.0.0.1; the plant and the sensor gateway need different ports when their "
       "hosts are equal"},
      {"devices.plant={port: 47101}",
       "devices.plant.port: port 47101 is also the default devices.sensor_gateway.port on the "
       "same host 127.0.0.1"},
  };
  for (const auto& c : cases) {
    const Diagnostic d = only_from(failure({c.argument}), c.argument);
    EXPECT_NE(d.message.find(c.message), std::string::npos) << c.argument << "\n" << d.message;
  }
}

TEST(Overrides, EqualPortsOnDifferentHostsAreFine) {
  const Scenario s =
      load_scenario(kExperiment, {"devices.sensor_gateway={host: 127.0.0.2, port: 47100}"});
  EXPECT_EQ(s.devices.sensor_gateway.port, s.devices.plant.port);
}

TEST(Overrides, MalformedOverrides) {
  for (const std::string arg : {"controller.horizon.Ny", "=5", "controller..Ny=5",
                                "timing.duration.x=1", "controller.q=[1, 2"}) {
    const std::vector<Diagnostic> ds = failure({arg});
    ASSERT_EQ(ds.size(), 1U) << arg;
    EXPECT_EQ(ds[0].mark.source, "--set " + arg);
  }
}

}  // namespace
}  // namespace smcpc::config
