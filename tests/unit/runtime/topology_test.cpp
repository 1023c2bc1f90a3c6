#include "smcpc/runtime/topology.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "smcpc/config/load.hpp"

namespace smcpc::runtime {
namespace {

config::Scenario paper(const std::vector<std::string>& overrides = {}) {
  return config::load_scenario(std::string(SMCPC_SOURCE_DIR) + "/config/paper-experiment.yaml",
                               overrides);
}

int expected(const std::vector<MatchExpectation>& e, SampleKind topic, bool readers) {
  for (const auto& m : e) {
    if (m.topic == topic && m.readers == readers) return m.count;
  }
  return -1;
}

TEST(Topology, PaperExperimentHasOneProcessPerRole) {
  const auto t = plan_topology(paper());
  std::vector<std::string> ids;
  for (const auto& p : t.processes) ids.push_back(p.id);
  EXPECT_EQ(ids,
            (std::vector<std::string>{"plant", "sensor-gateway", "actuator-gateway/abs1",
                                      "actuator-gateway/abs2", "actuator-gateway/abs3",
                                      "cloud-node/cloud-a", "cloud-node/cloud-b", "recorder"}));
  const auto* a = t.find(ProcessKind::cloud_node, "cloud-a");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->agents, (std::vector<int>{0, 1}));
  EXPECT_EQ(a->host, "localhost");
  EXPECT_EQ(a->vendor, "inprocess");
  EXPECT_EQ(t.find(ProcessKind::cloud_node, "cloud-c"), nullptr);
  // The recorder stops last, so that it sees the end.
  for (const auto& p : t.processes) {
    if (p.kind != ProcessKind::recorder) {
      EXPECT_LT(p.stop_order, t.processes.back().stop_order);
    }
  }
}

TEST(Topology, EachProcessWaitsForEveryReaderOfWhatItWritesAndEveryWriter) {
  const auto t = plan_topology(paper());
  const int n = static_cast<int>(t.processes.size());
  const auto plant = expected_matches(t, *t.find(ProcessKind::plant, "plant"));
  EXPECT_EQ(expected(plant, SampleKind::truth, true), 1);    // the recorder
  EXPECT_EQ(expected(plant, SampleKind::status, true), n);   // everyone reads status
  EXPECT_EQ(expected(plant, SampleKind::status, false), n);  // every participant writes it
  EXPECT_EQ(expected(plant, SampleKind::pose, false), -1);   // it reads no pose
  // Routed topics count per partition: cloud-b's predictions are read by
  // cloud-a only (abs3's neighbours are both on cloud-a), its commands by
  // abs3's gateway only, and its pose reader matches the sensor gateway's
  // writer of cloud-b's partition only.
  const auto cloud = expected_matches(t, *t.find(ProcessKind::cloud_node, "cloud-b"));
  EXPECT_EQ(expected(cloud, SampleKind::prediction, true), 1);
  EXPECT_EQ(expected(cloud, SampleKind::prediction, false), 1);
  EXPECT_EQ(expected(cloud, SampleKind::command, true), 1);
  EXPECT_EQ(expected(cloud, SampleKind::pose, false), 1);
  // cloud-a's agents are each other's neighbours: it reads its own
  // predictions too, and both clouds read cloud-a's.
  const auto cloud_a = expected_matches(t, *t.find(ProcessKind::cloud_node, "cloud-a"));
  EXPECT_EQ(expected(cloud_a, SampleKind::prediction, true), 2);
  EXPECT_EQ(expected(cloud_a, SampleKind::prediction, false), 2);
  EXPECT_EQ(expected(cloud_a, SampleKind::command, true), 2);
  const auto sensor = expected_matches(t, *t.find(ProcessKind::sensor_gateway, "sensor-gateway"));
  EXPECT_EQ(expected(sensor, SampleKind::pose, true), 2);  // the cloud nodes (discrete)
  const auto table = plan_topology(paper({"plant.model=table"}));
  const auto sensor_table =
      expected_matches(table, *table.find(ProcessKind::sensor_gateway, "sensor-gateway"));
  EXPECT_EQ(expected(sensor_table, SampleKind::pose, true), 5);  // + the gateways' attitude
}

TEST(Topology, PerAgentTopicsAreRoutedByTheCloudOfTheirAgent) {
  const auto t = plan_topology(paper());
  const std::string a = "smcpc/cloud/cloud-a", b = "smcpc/cloud/cloud-b";
  EXPECT_EQ(t.agent_partition, (std::vector<std::string>{a, a, b}));
  auto part = [&](ProcessKind kind, const std::string& name, SampleKind k) {
    return t.find(kind, name)->partitions[static_cast<std::size_t>(k)];
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(part(ProcessKind::sensor_gateway, "sensor-gateway", SampleKind::pose).writes,
            (V{a, b}));
  EXPECT_EQ(part(ProcessKind::cloud_node, "cloud-b", SampleKind::pose).reads, (V{b}));
  EXPECT_EQ(part(ProcessKind::cloud_node, "cloud-b", SampleKind::prediction).reads, (V{a}));
  EXPECT_EQ(part(ProcessKind::cloud_node, "cloud-b", SampleKind::prediction).writes, (V{b}));
  EXPECT_EQ(part(ProcessKind::cloud_node, "cloud-a", SampleKind::prediction).reads, (V{a, b}));
  EXPECT_EQ(part(ProcessKind::cloud_node, "cloud-a", SampleKind::command).writes, (V{a}));
  EXPECT_EQ(part(ProcessKind::actuator_gateway, "abs3", SampleKind::command).reads, (V{b}));
  // Discrete plant: the gateways read no poses, so no pose partition.
  EXPECT_TRUE(part(ProcessKind::actuator_gateway, "abs3", SampleKind::pose).reads.empty());
  const auto table = plan_topology(paper({"plant.model=table"}));
  EXPECT_EQ(table.find(ProcessKind::actuator_gateway, "abs1")
                ->partitions[static_cast<std::size_t>(SampleKind::pose)]
                .reads,
            (V{a}));
  // Truth and status go everywhere they are read: not routed.
  EXPECT_FALSE(routed(SampleKind::truth));
  EXPECT_FALSE(routed(SampleKind::status));
  EXPECT_TRUE(part(ProcessKind::plant, "plant", SampleKind::truth).writes.empty());
}

TEST(Topology, HostsVendorsAndGatewayGroupsComeFromTheFile) {
  const auto s = paper({"hosts={cloud-b: node2, plant: table}",
                        "launch.vendors={cloud-b: cyclonedds}", "transport.vendor=fastdds",
                        "devices.actuator_gateways=[{name: gw, agents: [abs1, abs2, abs3]}]"});
  const auto t = plan_topology(s);
  EXPECT_EQ(t.processes.size(), 6u);
  const auto* gw = t.find(ProcessKind::actuator_gateway, "gw");
  ASSERT_NE(gw, nullptr);
  EXPECT_EQ(gw->agents, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(t.find(ProcessKind::cloud_node, "cloud-b")->host, "node2");
  EXPECT_EQ(t.find(ProcessKind::cloud_node, "cloud-b")->vendor, "cyclonedds");
  EXPECT_EQ(t.find(ProcessKind::cloud_node, "cloud-a")->vendor, "fastdds");
  EXPECT_EQ(t.find(ProcessKind::plant, "plant")->host, "table");
  EXPECT_EQ(t.find(ProcessKind::recorder, "recorder")->host, "localhost");
}

TEST(LaunchConfig, RestartPoliciesAndTimesAreRead) {
  const auto s =
      paper({"launch.restart={actuator-gateway: {policy: on-failure, retries: 2, "
             "backoff: 0.25}, cloud-node: never}",
             "launch.grace_period=2", "launch.wait_report=1.5", "timing.clock=realtime"});
  const auto& r = s.launch.restart.at("actuator-gateway");
  EXPECT_EQ(r.policy, config::RestartPolicy::on_failure);
  EXPECT_EQ(r.retries, 2);
  EXPECT_DOUBLE_EQ(r.backoff, 0.25);
  EXPECT_EQ(s.launch.restart.at("cloud-node").policy, config::RestartPolicy::never);
  EXPECT_EQ(s.launch.restart.count("plant"), 0u);
  EXPECT_DOUBLE_EQ(s.launch.grace_period, 2.0);
  EXPECT_DOUBLE_EQ(s.launch.wait_report, 1.5);
  EXPECT_DOUBLE_EQ(s.launch.start_timeout, 60.0);
}

}  // namespace
}  // namespace smcpc::runtime
