#include "smcpc/runtime/topology.hpp"

#include <algorithm>

namespace smcpc::runtime {
namespace {

std::string lookup(const std::map<std::string, std::string>& m, const std::string& key,
                   const std::string& fallback) {
  const auto it = m.find(key);
  return it == m.end() ? fallback : it->second;
}

}  // namespace

const char* process_kind_name(ProcessKind kind) noexcept {
  static constexpr const char* kNames[] = {"plant", "sensor-gateway", "actuator-gateway",
                                           "cloud-node", "recorder"};
  return kNames[static_cast<int>(kind)];
}

const ProcessPlan* Topology::find(ProcessKind kind, const std::string& name) const {
  for (const auto& p : processes) {
    if (p.kind == kind && p.name == name) return &p;
  }
  return nullptr;
}

Topology plan_topology(const config::Scenario& s) {
  Topology t;
  // Stop order: the producers of the loop first, so that nothing waits on
  // a process already gone; the recorder last, so that it sees the end.
  auto add = [&](ProcessKind kind, std::string name, std::vector<int> agents,
                 std::vector<SampleKind> reads, std::vector<SampleKind> writes, int order) {
    ProcessPlan p;
    p.kind = kind;
    p.id = kind == ProcessKind::actuator_gateway || kind == ProcessKind::cloud_node
               ? std::string(process_kind_name(kind)) + "/" + name
               : name;
    p.host = lookup(s.launch.hosts, name, "localhost");
    p.vendor = lookup(s.launch.vendors, name, s.transport.vendor);
    p.name = std::move(name);
    p.agents = std::move(agents);
    // Every process reads the status topic: the start barrier's second
    // phase (services/common/run_member.hpp) waits for everyone's "ready".
    if (std::find(reads.begin(), reads.end(), SampleKind::status) == reads.end()) {
      reads.push_back(SampleKind::status);
    }
    p.reads = std::move(reads);
    writes.push_back(SampleKind::status);
    p.writes = std::move(writes);
    p.stop_order = order;
    t.processes.push_back(std::move(p));
  };
  add(ProcessKind::plant, "plant", {}, {}, {SampleKind::truth}, 0);
  add(ProcessKind::sensor_gateway, "sensor-gateway", {}, {}, {SampleKind::pose}, 0);
  // Commands; and, table, poses: the attitude for the valves' allocation
  // and in lockstep the pace of the plant (actuator_gateway/main.cpp).
  std::vector<SampleKind> gateway_reads{SampleKind::command};
  if (s.plant.model == config::PlantModel::table) gateway_reads.push_back(SampleKind::pose);
  if (s.devices.actuator_gateways.empty()) {
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      add(ProcessKind::actuator_gateway, s.agents[i].name, {static_cast<int>(i)}, gateway_reads, {},
          1);
    }
  } else {
    for (const auto& g : s.devices.actuator_gateways) {
      std::vector<int> agents;
      for (const auto& a : g.agents) agents.push_back(s.agent_index(a));
      add(ProcessKind::actuator_gateway, g.name, std::move(agents), gateway_reads, {}, 1);
    }
  }
  for (const auto& c : s.clouds) {
    std::vector<int> agents;
    for (const auto& a : c.agents) agents.push_back(s.agent_index(a));
    add(ProcessKind::cloud_node, c.name, std::move(agents),
        {SampleKind::pose, SampleKind::prediction}, {SampleKind::command, SampleKind::prediction},
        1);
  }
  add(ProcessKind::recorder, "recorder", {}, {SampleKind::truth, SampleKind::status}, {}, 2);
  return t;
}

std::vector<MatchExpectation> expected_matches(const Topology& t, const ProcessPlan& p) {
  std::vector<MatchExpectation> out;
  const int participants = static_cast<int>(t.processes.size());
  for (SampleKind w : p.writes) {
    const int readers = static_cast<int>(
        std::count_if(t.processes.begin(), t.processes.end(), [&](const ProcessPlan& q) {
          return std::find(q.reads.begin(), q.reads.end(), w) != q.reads.end();
        }));
    out.push_back({w, true, readers});
  }
  for (SampleKind r : p.reads) out.push_back({r, false, participants});
  return out;
}

}  // namespace smcpc::runtime
