// What `smcpc launch` would start, checked without starting it: each
// process's command line, restart policy and stop order, and which
// processes a host takes.

#include "launch_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "smcpc/config/load.hpp"

namespace smcpc::launch {
namespace {

using Argv = std::vector<std::string>;

config::Scenario paper(const std::vector<std::string>& overrides = {}) {
  return config::load_scenario(std::string(SMCPC_SOURCE_DIR) + "/config/paper-experiment.yaml",
                               overrides);
}

LaunchRequest request() {
  return LaunchRequest{"/opt/smcpc/bin", "run.yaml", {"a.b=1", "c=2"}, "out/x"};
}

ChildSpec spec_of(const config::Scenario& s, runtime::ProcessKind kind, const std::string& name) {
  const auto topology = runtime::plan_topology(s);
  const auto* p = topology.find(kind, name);
  EXPECT_NE(p, nullptr) << name;
  return child_spec(s, *p, request());
}

TEST(LaunchPlan, EachKindGetsItsProgramAndFlagsInOrder) {
  const auto s = paper({"transport.vendor=fastdds"});
  const Argv common{"--config", "run.yaml", "--set", "a.b=1", "--set", "c=2"};
  auto with = [&](const std::string& program, const Argv& tail) {
    Argv argv{"/opt/smcpc/bin/" + program};
    argv.insert(argv.end(), common.begin(), common.end());
    argv.insert(argv.end(), tail.begin(), tail.end());
    return argv;
  };
  EXPECT_EQ(spec_of(s, runtime::ProcessKind::plant, "plant").argv,
            with("smcpc-plant", {"--stats", "out/x/stats/plant.json"}));
  EXPECT_EQ(spec_of(s, runtime::ProcessKind::sensor_gateway, "sensor-gateway").argv,
            with("smcpc-sensor-gateway", {"--stats", "out/x/stats/sensor-gateway.json"}));
  EXPECT_EQ(spec_of(s, runtime::ProcessKind::cloud_node, "cloud-a").argv,
            with("smcpc-cloud-node",
                 {"--node", "cloud-a", "--stats", "out/x/stats/cloud-node_cloud-a.json"}));
  EXPECT_EQ(spec_of(s, runtime::ProcessKind::actuator_gateway, "abs2").argv,
            with("smcpc-actuator-gateway",
                 {"--gateway", "abs2", "--stats", "out/x/stats/actuator-gateway_abs2.json"}));
  // The recorder writes the run's outputs, and no --stats.
  EXPECT_EQ(spec_of(s, runtime::ProcessKind::recorder, "recorder").argv,
            with("smcpc-recorder", {"--out", "out/x"}));
}

TEST(LaunchPlan, RealtimeProcessesAwaitTheirPeersAndLockstepOnesNeedNotBeTold) {
  const auto lockstep = paper({"transport.vendor=fastdds"});
  const auto realtime = paper({"transport.vendor=fastdds", "timing.clock=realtime"});
  const auto realtime_topology = runtime::plan_topology(realtime);
  const auto lockstep_topology = runtime::plan_topology(lockstep);
  for (const auto& p : realtime_topology.processes) {
    const auto rt = child_spec(realtime, p, request()).argv;
    EXPECT_EQ(rt.back(), "--await-peers") << p.id;
    const auto* same = lockstep_topology.find(p.kind, p.name);
    ASSERT_NE(same, nullptr);
    const auto ls = child_spec(lockstep, *same, request()).argv;
    EXPECT_EQ(std::count(ls.begin(), ls.end(), "--await-peers"), 0) << p.id;
    EXPECT_EQ(Argv(rt.begin(), rt.end() - 1), ls) << p.id;
  }
}

TEST(LaunchPlan, ClockSkewIsPassedToEveryProcessExactly) {
  const auto s = paper({"transport.vendor=fastdds"});
  auto r = request();
  r.clock_skew = -0.0123456789;
  for (const auto& p : runtime::plan_topology(s).processes) {
    const auto argv = child_spec(s, p, r).argv;
    const auto it = std::find(argv.begin(), argv.end(), "--clock-skew");
    ASSERT_NE(it, argv.end()) << p.id;
    ASSERT_NE(it + 1, argv.end()) << p.id;
    EXPECT_EQ(std::stod(*(it + 1)), -0.0123456789) << p.id << ": the value survives the text";
    const auto plain = child_spec(s, p, request()).argv;
    EXPECT_EQ(std::count(plain.begin(), plain.end(), "--clock-skew"), 0) << p.id;
  }
}

TEST(LaunchPlan, RestartPolicyAndStopOrderComeFromTheScenarioAndTopology) {
  const auto s =
      paper({"transport.vendor=fastdds", "timing.clock=realtime",
             "launch.restart={cloud-node: {policy: on-failure, retries: 4, backoff: 0.25}}"});
  const auto topology = runtime::plan_topology(s);
  for (const auto& p : topology.processes) {
    const auto spec = child_spec(s, p, request());
    EXPECT_EQ(spec.name, p.id);
    EXPECT_EQ(spec.stop_order, p.stop_order);
    if (p.kind == runtime::ProcessKind::cloud_node) {
      EXPECT_EQ(spec.restart.kind, RestartPolicy::on_failure) << p.id;
      EXPECT_EQ(spec.restart.max_restarts, 4);
      EXPECT_DOUBLE_EQ(spec.restart.backoff_s, 0.25);
    } else {
      EXPECT_EQ(spec.restart.kind, RestartPolicy::never) << p.id;
    }
    EXPECT_NO_THROW(validate(spec)) << p.id;
  }
}

TEST(LaunchPlan, AHostTakesOnlyWhatHostsPlacesOnIt) {
  const auto s = paper({"transport.vendor=fastdds", "hosts={cloud-b: node2, plant: table}"});
  const auto topology = runtime::plan_topology(s);
  const auto node2 = processes_on(topology, "node2");
  ASSERT_EQ(node2.here.size(), 1u);
  EXPECT_EQ(node2.here.front()->id, "cloud-node/cloud-b");
  EXPECT_EQ(node2.elsewhere.size(), topology.processes.size() - 1);
  EXPECT_NE(std::find(node2.elsewhere.begin(), node2.elsewhere.end(), "plant on table"),
            node2.elsewhere.end());
  const auto local = processes_on(topology, "localhost");
  EXPECT_EQ(local.here.size(), topology.processes.size() - 2);
  EXPECT_TRUE(processes_on(topology, "nowhere").here.empty());
}

TEST(LaunchPlan, RunIdIsFreshPerLaunchOnOneHostAndSharedAcrossHosts) {
  const auto s = paper({"name=paper exp.v2"});
  // One host: the nonce makes each launch its own run.
  const auto a = run_id(s, false, "file", 1);
  const auto b = run_id(s, false, "file", 2);
  EXPECT_EQ(a, "paper-exp-v2-0000000000000001");  // only name characters kept
  EXPECT_NE(a, b);
  // Several hosts: the file's bytes decide, whatever the nonce, so the
  // launchers of one run agree; another file is another run.
  const auto h1 = run_id(s, true, "bytes of the file", 1);
  EXPECT_EQ(h1, run_id(s, true, "bytes of the file", 99));
  EXPECT_NE(h1, run_id(s, true, "bytes of the file!", 1));
  EXPECT_EQ(h1.rfind("paper-exp-v2-", 0), 0u);
  // A run id in the scenario (or --set) wins.
  EXPECT_EQ(run_id(paper({"transport.run_id=mine"}), true, "x", 1), "mine");
  // Every id is a valid transport.run_id: the children get it through --set.
  const auto long_name = paper({"name=" + std::string(100, 'n')});
  const auto id = run_id(long_name, false, "", ~0ULL);
  EXPECT_LE(id.size(), config::kMaxRunIdLength);
  EXPECT_EQ(paper({"transport.run_id=" + id}).transport.run_id, id);
}

}  // namespace
}  // namespace smcpc::launch
