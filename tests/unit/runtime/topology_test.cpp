#include "smcpc/runtime/topology.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <string>

#include "smcpc/config/load.hpp"
#include "smcpc/config/schema_table.hpp"

namespace smcpc::runtime {
namespace {

config::Scenario paper(const std::vector<std::string>& overrides = {}) {
  return config::load_scenario(std::string(SMCPC_SOURCE_DIR) + "/config/paper-experiment.yaml",
                               overrides);
}

int expected(const std::vector<MatchExpectation>& e, Topic topic, bool readers) {
  for (const auto& m : e) {
    if (m.topic == topic && m.readers == readers) return m.count;
  }
  return -1;
}

// launch.restart's keys (the schema's kProcessKinds) are the process kinds'
// names, in order: the two lists cannot drift.
TEST(Topology, ProcessKindNamesAreTheSchemasRestartKeys) {
  const ProcessKind kinds[] = {ProcessKind::plant, ProcessKind::sensor_gateway,
                               ProcessKind::actuator_gateway, ProcessKind::cloud_node,
                               ProcessKind::recorder};
  ASSERT_EQ(std::size(kinds), std::size(config::kProcessKinds));
  for (std::size_t i = 0; i < std::size(kinds); ++i) {
    EXPECT_EQ(std::string(process_kind_name(kinds[i])), std::string(config::kProcessKinds[i]));
  }
}

// Each kind steps after what it consumes on one machine: actuator gateway
// before the plant integrates its frame, sensor gateway after the plant's
// capture, cloud nodes after the poses.
TEST(Topology, TickOffsetsOrderTheKindsWithinThePeriod) {
  EXPECT_EQ(tick_offset(ProcessKind::plant), 0.0);
  EXPECT_LT(tick_offset(ProcessKind::plant), tick_offset(ProcessKind::actuator_gateway));
  EXPECT_LT(tick_offset(ProcessKind::actuator_gateway), tick_offset(ProcessKind::sensor_gateway));
  EXPECT_LT(tick_offset(ProcessKind::sensor_gateway), tick_offset(ProcessKind::cloud_node));
  EXPECT_LT(tick_offset(ProcessKind::cloud_node), 1.0);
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
  EXPECT_EQ(expected(plant, Topic::truth, true), 1);    // the recorder
  EXPECT_EQ(expected(plant, Topic::status, true), n);   // everyone reads status
  EXPECT_EQ(expected(plant, Topic::status, false), n);  // every participant writes it
  EXPECT_EQ(expected(plant, Topic::pose, false), -1);   // it reads no pose
  // A process has writers of what it publishes only: the recorder's truth
  // reader matches the plant's writer and nobody else's.
  const auto recorder = expected_matches(t, *t.find(ProcessKind::recorder, "recorder"));
  EXPECT_EQ(expected(recorder, Topic::truth, false), 1);
  // Routed topics count per partition: cloud-b's predictions are read by
  // cloud-a only (abs3's neighbours are both on cloud-a), its commands by
  // abs3's gateway only, and its pose reader matches the sensor gateway's
  // writer of cloud-b's partition only.
  const auto cloud = expected_matches(t, *t.find(ProcessKind::cloud_node, "cloud-b"));
  EXPECT_EQ(expected(cloud, Topic::prediction, true), 1);
  EXPECT_EQ(expected(cloud, Topic::prediction, false), 1);
  EXPECT_EQ(expected(cloud, Topic::command, true), 1);
  EXPECT_EQ(expected(cloud, Topic::pose, false), 1);
  // cloud-a's agents are each other's neighbours: it reads its own
  // predictions too, and both clouds read cloud-a's.
  const auto cloud_a = expected_matches(t, *t.find(ProcessKind::cloud_node, "cloud-a"));
  EXPECT_EQ(expected(cloud_a, Topic::prediction, true), 2);
  EXPECT_EQ(expected(cloud_a, Topic::prediction, false), 2);
  EXPECT_EQ(expected(cloud_a, Topic::command, true), 2);
  const auto sensor = expected_matches(t, *t.find(ProcessKind::sensor_gateway, "sensor-gateway"));
  EXPECT_EQ(expected(sensor, Topic::pose, true), 2);  // the cloud nodes (discrete)
  const auto table = plan_topology(paper({"plant.model=table"}));
  const auto sensor_table =
      expected_matches(table, *table.find(ProcessKind::sensor_gateway, "sensor-gateway"));
  EXPECT_EQ(expected(sensor_table, Topic::pose, true), 5);  // + the gateways' attitude
}

TEST(Topology, PerAgentTopicsAreRoutedByTheCloudOfTheirAgent) {
  const auto t = plan_topology(paper());
  const std::string a = "smcpc/cloud/cloud-a", b = "smcpc/cloud/cloud-b";
  EXPECT_EQ(t.agent_partition, (std::vector<std::string>{a, a, b}));
  auto part = [&](ProcessKind kind, const std::string& name, Topic k) {
    return t.find(kind, name)->partitions[static_cast<std::size_t>(k)];
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(part(ProcessKind::sensor_gateway, "sensor-gateway", Topic::pose).writes, (V{a, b}));
  EXPECT_EQ(part(ProcessKind::cloud_node, "cloud-b", Topic::pose).reads, (V{b}));
  EXPECT_EQ(part(ProcessKind::cloud_node, "cloud-b", Topic::prediction).reads, (V{a}));
  EXPECT_EQ(part(ProcessKind::cloud_node, "cloud-b", Topic::prediction).writes, (V{b}));
  EXPECT_EQ(part(ProcessKind::cloud_node, "cloud-a", Topic::prediction).reads, (V{a, b}));
  EXPECT_EQ(part(ProcessKind::cloud_node, "cloud-a", Topic::command).writes, (V{a}));
  EXPECT_EQ(part(ProcessKind::actuator_gateway, "abs3", Topic::command).reads, (V{b}));
  // Discrete plant: the gateways read no poses, so no pose partition.
  EXPECT_TRUE(part(ProcessKind::actuator_gateway, "abs3", Topic::pose).reads.empty());
  const auto table = plan_topology(paper({"plant.model=table"}));
  EXPECT_EQ(table.find(ProcessKind::actuator_gateway, "abs1")
                ->partitions[static_cast<std::size_t>(Topic::pose)]
                .reads,
            (V{a}));
  // Truth and status go everywhere they are read: not routed.
  EXPECT_FALSE(routed(Topic::truth));
  EXPECT_FALSE(routed(Topic::status));
  EXPECT_TRUE(part(ProcessKind::plant, "plant", Topic::truth).writes.empty());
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
