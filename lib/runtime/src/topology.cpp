#include "smcpc/runtime/topology.hpp"

#include <algorithm>
#include <utility>

namespace smcpc::runtime {
namespace {

std::string lookup(const std::map<std::string, std::string>& m, const std::string& key,
                   const std::string& fallback) {
  const auto it = m.find(key);
  return it == m.end() ? fallback : it->second;
}

std::vector<std::string> sorted_unique(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// The sorted, distinct partitions of some agents.
std::vector<std::string> partitions_of(const Topology& t, const std::vector<int>& agents) {
  std::vector<std::string> out;
  out.reserve(agents.size());
  for (int a : agents) out.push_back(t.agent_partition[static_cast<std::size_t>(a)]);
  return sorted_unique(std::move(out));
}

// Which agents' samples of each routed topic a process writes and reads.
void plan_partitions(const config::Scenario& s, Topology& t) {
  auto kind = [](ProcessPlan& p, Topic k) -> PartitionPlan& {
    return p.partitions[static_cast<std::size_t>(k)];
  };
  auto pose = [&](ProcessPlan& p) -> PartitionPlan& { return kind(p, Topic::pose); };
  for (auto& p : t.processes) {
    const auto own = partitions_of(t, p.agents);
    switch (p.kind) {
      case ProcessKind::sensor_gateway:
        pose(p).writes = every_partition(t);
        break;
      case ProcessKind::actuator_gateway:
        kind(p, Topic::command).reads = own;
        if (std::find(p.reads.begin(), p.reads.end(), Topic::pose) != p.reads.end()) {
          pose(p).reads = own;
        }
        break;
      case ProcessKind::cloud_node: {
        pose(p).reads = own;
        kind(p, Topic::command).writes = own;
        kind(p, Topic::prediction).writes = own;
        std::vector<int> neighbours;
        for (int a : p.agents) {
          for (const auto& n : s.agents[static_cast<std::size_t>(a)].neighbors) {
            neighbours.push_back(s.agent_index(n));
          }
        }
        kind(p, Topic::prediction).reads = partitions_of(t, neighbours);
        break;
      }
      case ProcessKind::plant:
      case ProcessKind::recorder:
        break;
    }
  }
}

}  // namespace

std::vector<std::string> every_partition(const Topology& t) {
  return sorted_unique(t.agent_partition);
}

bool routed(Topic topic) noexcept {
  return topic == Topic::pose || topic == Topic::prediction || topic == Topic::command;
}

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
                 std::vector<Topic> reads, std::vector<Topic> writes, int order) {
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
    if (std::find(reads.begin(), reads.end(), Topic::status) == reads.end()) {
      reads.push_back(Topic::status);
    }
    p.reads = std::move(reads);
    writes.push_back(Topic::status);
    p.writes = std::move(writes);
    p.stop_order = order;
    t.processes.push_back(std::move(p));
  };
  add(ProcessKind::plant, "plant", {}, {}, {Topic::truth}, 0);
  add(ProcessKind::sensor_gateway, "sensor-gateway", {}, {}, {Topic::pose}, 0);
  // Commands; and, table, poses: the attitude for the valves' allocation
  // and in lockstep the pace of the plant (actuator_gateway/main.cpp).
  std::vector<Topic> gateway_reads{Topic::command};
  if (s.plant.model == config::PlantModel::table) gateway_reads.push_back(Topic::pose);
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
    add(ProcessKind::cloud_node, c.name, std::move(agents), {Topic::pose, Topic::prediction},
        {Topic::command, Topic::prediction}, 1);
  }
  add(ProcessKind::recorder, "recorder", {}, {Topic::truth, Topic::status}, {}, 2);
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const int c = s.cloud_of(static_cast<int>(i));
    t.agent_partition.push_back("smcpc/cloud/" + s.clouds[static_cast<std::size_t>(c)].name);
  }
  plan_partitions(s, t);
  return t;
}

std::vector<MatchExpectation> expected_matches(const Topology& t, const ProcessPlan& p) {
  std::vector<MatchExpectation> out;
  auto reads = [](const ProcessPlan& q, Topic k) {
    return std::find(q.reads.begin(), q.reads.end(), k) != q.reads.end();
  };
  auto writes = [](const ProcessPlan& q, Topic k) {
    return std::find(q.writes.begin(), q.writes.end(), k) != q.writes.end();
  };
  auto part = [](const ProcessPlan& q, Topic k) -> const PartitionPlan& {
    return q.partitions[static_cast<std::size_t>(k)];
  };
  auto has = [](const std::vector<std::string>& v, const std::string& x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  for (Topic w : p.writes) {
    int readers = 0;
    for (const auto& q : t.processes) {
      if (!reads(q, w)) continue;
      if (!routed(w)) {
        ++readers;
        continue;
      }
      for (const auto& partition : part(p, w).writes) readers += has(part(q, w).reads, partition);
    }
    out.push_back({w, true, readers});
  }
  for (Topic r : p.reads) {
    if (!routed(r)) {
      int writers = 0;
      for (const auto& q : t.processes) writers += writes(q, r);
      out.push_back({r, false, writers});
      continue;
    }
    int writers = 0;
    for (const auto& q : t.processes) {
      for (const auto& partition : part(q, r).writes) writers += has(part(p, r).reads, partition);
    }
    out.push_back({r, false, writers});
  }
  return out;
}

}  // namespace smcpc::runtime
