// network: the seed and the impairments load as written, default to a
// perfect network, and every bad entry is refused at its line and column.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "smcpc/config/load.hpp"

namespace smcpc::config {
namespace {

const std::string kBase = R"(timing: {duration: 10}
clouds:
  - {name: a, intra_delay: 1, agents: [abs1, abs2]}
agents:
  - {name: abs1, mass: 1, inertia: 1, sensor_delay: 0, actuator_delay: 1, neighbors: [abs2]}
  - {name: abs2, mass: 1, inertia: 1, sensor_delay: 0, actuator_delay: 1, neighbors: [abs1]}
)";

std::vector<Diagnostic> failure_of(const std::string& network) {
  try {
    load_scenario_from_string(kBase + network, "net.yaml");
  } catch (const ConfigError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "expected ConfigError for\n" << network;
  return {};
}

// The one diagnostic of `network`, which must be at `line`:`column` of the
// whole file and contain `text`.
void expect_refused(const std::string& network, int line, int column, const std::string& text) {
  const auto ds = failure_of(network);
  ASSERT_EQ(ds.size(), 1U) << network;
  EXPECT_EQ(ds[0].mark.source, "net.yaml");
  EXPECT_EQ(ds[0].mark.line, line) << ds[0].message;
  EXPECT_EQ(ds[0].mark.column, column) << ds[0].message;
  EXPECT_NE(ds[0].message.find(text), std::string::npos) << ds[0].message;
}

TEST(Network, AbsentIsAPerfectNetwork) {
  const Scenario s = load_scenario_from_string(kBase, "net.yaml");
  EXPECT_EQ(s.network.seed, 1U);
  EXPECT_TRUE(s.network.impairments.empty());
}

TEST(Network, EntriesLoadAsWritten) {
  const Scenario s = load_scenario_from_string(kBase + R"(network:
  seed: 77
  impairments:
    - {flow: prediction, from: [abs1], to: [abs2], loss: 0.2, burst: 1.5, extra_delay: [0, 2]}
    - {loss: 0.05}
    - {flow: command, extra_delay: [1, 1]}
)",
                                               "net.yaml");
  EXPECT_EQ(s.network.seed, 77U);
  ASSERT_EQ(s.network.impairments.size(), 3U);
  const auto& a = s.network.impairments[0];
  EXPECT_EQ(a.flow, Flow::prediction);
  EXPECT_EQ(a.from, std::vector<std::string>{"abs1"});
  EXPECT_EQ(a.to, std::vector<std::string>{"abs2"});
  EXPECT_EQ(a.loss, 0.2);
  EXPECT_EQ(a.burst, 1.5);
  EXPECT_EQ(a.extra_delay, (std::array<int, 2>{0, 2}));
  EXPECT_EQ(a.mark.line, 10);
  const auto& b = s.network.impairments[1];
  EXPECT_EQ(b.flow, Flow::any);
  EXPECT_TRUE(b.from.empty());
  EXPECT_EQ(b.burst, 1.0);
  EXPECT_EQ(b.extra_delay, (std::array<int, 2>{0, 0}));
  EXPECT_EQ(s.network.impairments[2].flow, Flow::command);
  EXPECT_EQ(s.network.impairments[2].extra_delay, (std::array<int, 2>{1, 1}));
}

TEST(Network, BadEntriesAreRefusedAtTheirPosition) {
  // The network section starts on line 7; its first entry on line 9.
  const std::string head = "network:\n  impairments:\n";
  expect_refused(head + "    - {loss: 1.5}\n", 9, 14, "loss");
  expect_refused(head + "    - {loss: -0.1}\n", 9, 14, "loss");
  expect_refused(head + "    - {burst: 0.5}\n", 9, 15, "burst");
  expect_refused(head + "    - {loss: 0.9, burst: 2}\n", 9, 26, "loss <= burst / (burst + 1)");
  expect_refused(head + "    - {extra_delay: [2, 1]}\n", 9, 21, "min <= max");
  expect_refused(head + "    - {extra_delay: [0, 1.5]}\n", 9, 21, "whole numbers");
  expect_refused(head + "    - {extra_delay: [1]}\n", 9, 21, "extra_delay");
  expect_refused(head + "    - {extra_delay: [-1, 2]}\n", 9, 22, "extra_delay[0]");
  expect_refused(head + "    - {flow: sensor}\n", 9, 14, "pose");
  expect_refused(head + "    - {from: [abs9]}\n", 9, 15, "unknown agent 'abs9'");
  expect_refused(head + "    - {flow: pose, to: [abs1]}\n", 9, 24, "flow is not prediction");
  expect_refused(head + "    - {flow: prediction, to: [abs1, abs1]}\n", 9, 37, "twice");
  expect_refused(head + "    - {loss: 0.1, lost: 0.2}\n", 9, 19, "lost");
  expect_refused("network: {seed: -1}\n", 7, 17, "network.seed");
}

// transport.network, .interface and .peers (whether the interface exists is
// checked on the host that runs a process: tests/transport/lan_test.cpp).
TEST(TransportNetwork, LoopbackByDefaultLanWithInterfaceAndPeers) {
  const auto plain = load_scenario_from_string(kBase, "net.yaml");
  EXPECT_EQ(plain.transport.network, Network::loopback);
  EXPECT_TRUE(plain.transport.interface.empty());
  EXPECT_TRUE(plain.transport.peers.empty());
  const auto lan = load_scenario_from_string(
      kBase + "transport: {network: lan, interface: veth-a.1, peers: [10.0.0.2, 192.0.2.10]}\n",
      "net.yaml");
  EXPECT_EQ(lan.transport.network, Network::lan);
  EXPECT_EQ(lan.transport.interface, "veth-a.1");
  EXPECT_EQ(lan.transport.interface_mark.line, 7);
  EXPECT_EQ(lan.transport.peers, (std::vector<std::string>{"10.0.0.2", "192.0.2.10"}));
  // The interface may be given by address, and per host with --set.
  const auto by_address = load_scenario_from_string(kBase + "transport: {network: lan}\n",
                                                    "net.yaml", {"transport.interface=10.0.0.7"});
  EXPECT_EQ(by_address.transport.interface, "10.0.0.7");
}

TEST(TransportNetwork, BadValuesAreRefusedAtTheirPosition) {
  expect_refused("transport: {network: wan}\n", 7, 22, "loopback, lan");
  expect_refused("transport: {network: lan, peers: [10.0.0.1, 10.0.0.300]}\n", 7, 45,
                 "IPv4 address");
  expect_refused("transport: {network: lan, peers: [010.0.0.1]}\n", 7, 35, "dotted quad");
  expect_refused("transport: {network: lan, peers: 10.0.0.1}\n", 7, 34, "list of IPv4");
  expect_refused("transport: {network: lan, interface: 'eth 0'}\n", 7, 38, "interface name");
  expect_refused("transport: {interface: eth0}\n", 7, 24, "transport.network: lan");
  expect_refused("transport: {peers: [10.0.0.1]}\n", 7, 20, "transport.network: lan");
}

TEST(Network, ExtremesAreAccepted) {
  const Scenario s = load_scenario_from_string(kBase + R"(network:
  impairments:
    - {loss: 1, burst: 10}
    - {loss: 0, burst: 3, extra_delay: [0, 0]}
    - {loss: 0.6, burst: 2}
)",
                                               "net.yaml");
  EXPECT_EQ(s.network.impairments.size(), 3U);
}

}  // namespace
}  // namespace smcpc::config
