// The shipped scenarios load with the expected typed values; the derived
// accessors; per-agent controller merging; the plant and devices sections; the
// error format.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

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

TEST(LoadScenario, EveryShippedScenarioLoads) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kConfigDir)) {
    if (entry.path().extension() == ".yaml") {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  EXPECT_GE(files.size(), 2U);
  for (const std::string& file : files) {
    EXPECT_NO_THROW(load_scenario(file)) << file;
  }
}

// Every plant, devices and agents[].plant key, each with a value that differs
// from its default.
const std::string kPlantAndDevices = kBase + R"(plant:
  model: table
  substeps: 12
  thrusters:
    - {position: [0, -0.15], direction: [0, 1], force: 0.25, min_pulse: 0.005}
    - {position: [0.1, -0.15], direction: [1, 0], force: 0.3}
    - {position: [0, -0.15], direction: [-1, 0], min_pulse: 0}
    - {position: [0, 0.15], direction: [0.6, -0.8]}
    - {position: [0, 0.15], direction: [-1, 0]}
    - {position: [-0.05, 0.15], direction: [1, 0], force: 0.2, min_pulse: 0.01}
  disturbance: {constant_force: [0.001, -0.002], constant_torque: 0.0003, random_force: 0.002,
                thrust_error: 0.05, seed: 7}
  vicon: {rate: 120, noise: [0.001, 0.0015, 0.002], dropout: 0.01, seed: 18446744073709551615}
devices:
  plant: {host: 10.0.0.7, port: 48000}
  sensor_gateway: {host: 192.168.1.255, port: 48000}
  fail_safe_steps: 4
  resend_timeout: 0.035
  actuator_gateways:
    - {name: gw-a, agents: [abs1, abs3]}
    - {name: gw-b, agents: [abs2]}
)";

TEST(LoadScenario, PlantAndDevicesRoundTrip) {
  std::string yaml = kPlantAndDevices;
  const std::string abs2 = "  - {name: abs2, mass: 1, inertia: 1,";
  yaml.replace(yaml.find(abs2), abs2.size(),
               "  - {name: abs2, mass: 1, inertia: 1, plant: {mass: 20.5, inertia: 0.25},");
  const std::string abs3 = "  - {name: abs3, mass: 1, inertia: 1,";
  yaml.replace(yaml.find(abs3), abs3.size(),
               "  - {name: abs3, mass: 1, inertia: 1, plant: {mass: 3},");
  const std::string abs1 = "  - {name: abs1, mass: 1, inertia: 1,";
  ASSERT_NE(yaml.find(abs1), std::string::npos);
  yaml.replace(yaml.find(abs1), abs1.size(),
               "  - {name: abs1, mass: 1, inertia: 1, board: {host: 192.168.1.21, port: 8899},");
  const Scenario s = load_scenario_from_string(yaml, "devices.yaml");
  ASSERT_TRUE(s.agents[0].board.has_value());
  EXPECT_EQ(s.agents[0].board->host, "192.168.1.21");
  EXPECT_EQ(s.agents[0].board->port, 8899);
  EXPECT_FALSE(s.agents[1].board.has_value()) << "no board: the table's devices.plant";

  const PlantConfig& p = s.plant;
  EXPECT_EQ(p.model, PlantModel::table);
  EXPECT_EQ(p.substeps, 12);
  ASSERT_EQ(p.thrusters.size(), 6U);
  const ThrusterConfig& t0 = p.thrusters[0];
  EXPECT_EQ(t0.position, (std::array<double, 2>{0.0, -0.15}));
  EXPECT_EQ(t0.direction, (std::array<double, 2>{0.0, 1.0}));
  EXPECT_EQ(t0.force, 0.25);
  EXPECT_EQ(t0.min_pulse, 0.005);
  EXPECT_EQ(t0.mark.source, "devices.yaml");
  EXPECT_EQ(t0.mark.line, 19);
  EXPECT_EQ(t0.mark.column, 7);
  EXPECT_EQ(p.thrusters[1].position, (std::array<double, 2>{0.1, -0.15}));
  EXPECT_EQ(p.thrusters[1].force, 0.3);
  EXPECT_EQ(p.thrusters[1].min_pulse, 0.005);  // default
  EXPECT_EQ(p.thrusters[2].direction, (std::array<double, 2>{-1.0, 0.0}));
  EXPECT_EQ(p.thrusters[2].force, 0.25);  // default
  EXPECT_EQ(p.thrusters[2].min_pulse, 0.0);
  EXPECT_DOUBLE_EQ(p.thrusters[3].direction[0], 0.6);
  EXPECT_DOUBLE_EQ(p.thrusters[3].direction[1], -0.8);
  EXPECT_EQ(p.thrusters[5].position, (std::array<double, 2>{-0.05, 0.15}));
  EXPECT_EQ(p.thrusters[5].force, 0.2);
  EXPECT_EQ(p.thrusters[5].min_pulse, 0.01);
  EXPECT_EQ(p.disturbance.constant_force, (std::array<double, 2>{0.001, -0.002}));
  EXPECT_EQ(p.disturbance.constant_torque, 0.0003);
  EXPECT_EQ(p.disturbance.random_force, 0.002);
  EXPECT_EQ(p.disturbance.thrust_error, 0.05);
  EXPECT_EQ(p.disturbance.seed, 7U);
  EXPECT_EQ(p.vicon.rate, 120.0);
  EXPECT_EQ(p.vicon.noise, (Vec3{0.001, 0.0015, 0.002}));
  EXPECT_EQ(p.vicon.dropout, 0.01);
  EXPECT_EQ(p.vicon.seed, UINT64_MAX);

  const DevicesConfig& d = s.devices;
  EXPECT_EQ(d.plant.host, "10.0.0.7");
  EXPECT_EQ(d.plant.port, 48000);
  // The same port is fine on another host.
  EXPECT_EQ(d.sensor_gateway.host, "192.168.1.255");
  EXPECT_EQ(d.sensor_gateway.port, 48000);
  EXPECT_EQ(d.fail_safe_steps, 4);
  EXPECT_EQ(d.resend_timeout, 0.035);
  ASSERT_EQ(d.actuator_gateways.size(), 2U);
  EXPECT_EQ(d.actuator_gateways[0].name, "gw-a");
  EXPECT_EQ(d.actuator_gateways[0].agents, (std::vector<std::string>{"abs1", "abs3"}));
  EXPECT_EQ(d.actuator_gateways[0].mark.line, 34);
  EXPECT_EQ(d.actuator_gateways[1].name, "gw-b");
  EXPECT_EQ(d.actuator_gateways[1].agents, (std::vector<std::string>{"abs2"}));

  EXPECT_FALSE(s.agents[0].plant.mass.has_value());
  EXPECT_FALSE(s.agents[0].plant.inertia.has_value());
  EXPECT_EQ(s.agents[1].plant.mass, 20.5);
  EXPECT_EQ(s.agents[1].plant.inertia, 0.25);
  EXPECT_EQ(s.agents[2].plant.mass, 3.0);
  EXPECT_FALSE(s.agents[2].plant.inertia.has_value());
  EXPECT_EQ(s.agents[2].mass, 1.0);  // the controller's model is unchanged
}

TEST(LoadScenario, PlantAndDevicesDefaultsWhenAbsent) {
  const Scenario s = load_scenario_from_string(kBase, "base.yaml");
  const PlantConfig& p = s.plant;
  EXPECT_EQ(p.model, PlantModel::discrete);
  EXPECT_EQ(p.substeps, 10);
  EXPECT_TRUE(p.thrusters.empty());  // the paper's layout
  EXPECT_EQ(p.disturbance.constant_force, (std::array<double, 2>{0.0, 0.0}));
  EXPECT_EQ(p.disturbance.constant_torque, 0.0);
  EXPECT_EQ(p.disturbance.random_force, 0.0);
  EXPECT_EQ(p.disturbance.thrust_error, 0.0);
  EXPECT_EQ(p.disturbance.seed, 1U);
  EXPECT_EQ(p.vicon.rate, 100.0);
  EXPECT_EQ(p.vicon.noise, (Vec3{0.0, 0.0, 0.0}));
  EXPECT_EQ(p.vicon.dropout, 0.0);
  EXPECT_EQ(p.vicon.seed, 2U);
  const DevicesConfig& d = s.devices;
  EXPECT_EQ(d.plant.host, "127.0.0.1");
  EXPECT_EQ(d.plant.port, 47100);
  EXPECT_EQ(d.sensor_gateway.host, "127.0.0.1");
  EXPECT_EQ(d.sensor_gateway.port, 47101);
  EXPECT_EQ(d.fail_safe_steps, 3);
  EXPECT_EQ(d.resend_timeout, 0.02);
  EXPECT_TRUE(d.actuator_gateways.empty());  // one per agent
  for (const Agent& a : s.agents) {
    EXPECT_FALSE(a.plant.mass.has_value()) << a.name;
    EXPECT_FALSE(a.plant.inertia.has_value()) << a.name;
  }
}

TEST(LoadScenario, PartialSectionsKeepTheOtherDefaults) {
  const Scenario s = load_scenario_from_string(
      kBase +
          "plant: {vicon: {dropout: 0.5}, disturbance: {seed: 0}}\n"
          "devices: {plant: {host: 10.1.2.3}, sensor_gateway: {port: 50000}}\n",
      "partial.yaml");
  EXPECT_EQ(s.plant.model, PlantModel::discrete);
  EXPECT_EQ(s.plant.vicon.rate, 100.0);
  EXPECT_EQ(s.plant.vicon.dropout, 0.5);
  EXPECT_EQ(s.plant.vicon.seed, 2U);
  EXPECT_EQ(s.plant.disturbance.seed, 0U);
  EXPECT_EQ(s.devices.plant.host, "10.1.2.3");
  EXPECT_EQ(s.devices.plant.port, 47100);
  EXPECT_EQ(s.devices.sensor_gateway.host, "127.0.0.1");
  EXPECT_EQ(s.devices.sensor_gateway.port, 50000);
}

TEST(LoadScenario, NearlyUnitThrusterDirectionIsNormalised) {
  // Six digits are within 1e-6 of unit length; lib/devices wants 1e-9.
  const Scenario s = load_scenario_from_string(
      kPlantAndDevices, "devices.yaml", {"plant.thrusters.1.direction=[0.707107, 0.707107]"});
  const auto& d = s.plant.thrusters[1].direction;
  EXPECT_NEAR(std::hypot(d[0], d[1]), 1.0, 1e-15);
  EXPECT_NEAR(d[0], std::sqrt(0.5), 1e-15);
}

// The diagnostics of loading kBase with these overrides.
std::vector<Diagnostic> failure_of(const std::string& yaml, const std::vector<std::string>& sets) {
  try {
    load_scenario_from_string(yaml, "base.yaml", sets);
  } catch (const ConfigError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "expected ConfigError";
  return {};
}

TEST(LoadScenario, HostMustBeADottedQuad) {
  for (const std::string host :
       {"localhost", "256.0.0.1", "1.2.3", "1.2.3.4.5", "01.2.3.4", "1..2.3", "1.2.3.4.",
        "-1.2.3.4", "1.2.3.a", "1234.1.1.1", "\"\"", "[1, 2]"}) {
    const std::vector<Diagnostic> ds = failure_of(kBase, {"devices.plant.host=" + host});
    ASSERT_EQ(ds.size(), 1U) << host;
    EXPECT_NE(ds[0].message.find("devices.plant.host: expected an IPv4 address as a dotted quad"),
              std::string::npos)
        << ds[0].message;
  }
  for (const std::string host : {"0.0.0.0", "255.255.255.255", "10.0.0.1", "192.168.100.9"}) {
    EXPECT_EQ(load_scenario_from_string(kBase, "base.yaml", {"devices.plant.host=" + host})
                  .devices.plant.host,
              host);
  }
}

TEST(LoadScenario, SeedRange) {
  EXPECT_EQ(
      load_scenario_from_string(kBase, "base.yaml", {"plant.vicon.seed=+42"}).plant.vicon.seed,
      42U);
  for (const std::string seed : {"18446744073709551616", "-1", "1.0", "\"7\"", "1e3"}) {
    const std::vector<Diagnostic> ds = failure_of(kBase, {"plant.disturbance.seed=" + seed});
    ASSERT_EQ(ds.size(), 1U) << seed;
    EXPECT_NE(ds[0].message.find("plant.disturbance.seed: expected a non-negative integer"),
              std::string::npos)
        << ds[0].message;
  }
}

TEST(LoadScenario, GatewayCrossChecks) {
  const auto only = [](const std::vector<Diagnostic>& ds) {
    EXPECT_EQ(ds.size(), 1U);
    return ds.empty() ? std::string() : ds[0].message;
  };
  EXPECT_EQ(
      only(failure_of(kPlantAndDevices, {"devices.actuator_gateways.gw-b.agents=[abs2, abs3]"})),
      "agent 'abs3' is on two actuator gateways, actuator gateway 'gw-a' (base.yaml line 34) and "
      "actuator gateway 'gw-b'; an agent's boards are driven by exactly one gateway");
  EXPECT_EQ(
      only(failure_of(kPlantAndDevices, {"devices.actuator_gateways.gw-b.agents=[abs2, abs2]"})),
      "agent 'abs2' is listed twice in actuator gateway 'gw-b'");
  EXPECT_EQ(only(failure_of(kPlantAndDevices,
                            {"devices.actuator_gateways=[{name: gw-a, agents: [abs1, abs3]}]"})),
            "devices.actuator_gateways: agent abs2 is on no actuator gateway; when "
            "actuator_gateways is given, every agent must be listed in exactly one (omit it for "
            "one gateway per agent)");
  // A misspelt agent is unknown, and the agent meant is then missing.
  const std::vector<Diagnostic> unknown =
      failure_of(kPlantAndDevices, {"devices.actuator_gateways.gw-b.agents=[abs22]"});
  ASSERT_EQ(unknown.size(), 2U);
  // The file's diagnostics come first: the missing agent is at the file's key.
  EXPECT_EQ(unknown[0].mark.source, "base.yaml");
  EXPECT_EQ(unknown[0].mark.line, 33);
  EXPECT_NE(unknown[0].message.find("agent abs2 is on no actuator gateway"), std::string::npos);
  EXPECT_EQ(unknown[1].mark.source, "--set devices.actuator_gateways.gw-b.agents=[abs22]");
  EXPECT_EQ(unknown[1].message,
            "actuator gateway 'gw-b' lists unknown agent 'abs22' (did you mean 'abs2'?); agents: "
            "abs1, abs2, abs3");
  EXPECT_EQ(only(failure_of(kPlantAndDevices, {"devices.actuator_gateways.gw-a.agents=[abs1, "
                                               "abs2, abs3]",
                                               "devices.actuator_gateways.gw-b.agents=[]"})),
            "devices.actuator_gateways.gw-b.agents: expected a non-empty list of agent names, got "
            "an empty list");
  // Given but empty: every agent is missing, named in one diagnostic.
  const std::vector<Diagnostic> empty = failure_of(kBase, {"devices.actuator_gateways=[]"});
  ASSERT_EQ(empty.size(), 1U);
  EXPECT_NE(empty[0].message.find("agents abs1, abs2, abs3 are on no actuator gateway"),
            std::string::npos)
      << empty[0].message;
  EXPECT_EQ(empty[0].mark.source, "--set devices.actuator_gateways=[]");
}

TEST(LoadScenario, GatewayErrorsAreNotRepeatedForAGatewayWithABadName) {
  const std::vector<Diagnostic> ds =
      failure_of(kPlantAndDevices, {"devices.actuator_gateways.gw-b.name=gw.b"});
  ASSERT_EQ(ds.size(), 1U);
  EXPECT_NE(ds[0].message.find("expected a name without '.'"), std::string::npos) << ds[0].message;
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
