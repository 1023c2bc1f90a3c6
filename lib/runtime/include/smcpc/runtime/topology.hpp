#pragma once
// The processes a scenario implies when it runs distributed (`smcpc launch`,
// or the daemons started by hand or by systemd): one plant, one sensor
// gateway, one actuator gateway per devices.actuator_gateways entry (one per
// agent when there is none), one cloud-node daemon per cloud, one recorder.
// Every process derives the same topology from the same file, so each knows,
// without being told, which DDS endpoints it must see matched before step 0.

#include <array>
#include <string>
#include <vector>

#include "smcpc/config/scenario.hpp"
#include "smcpc/runtime/queued_bus.hpp"

namespace smcpc::runtime {

enum class ProcessKind { plant, sensor_gateway, actuator_gateway, cloud_node, recorder };
/// "plant", "sensor-gateway", "actuator-gateway", "cloud-node", "recorder".
const char* process_kind_name(ProcessKind kind) noexcept;

/// Routing of the per-agent topics (pose, prediction, command) by DDS
/// partition, so that a sample goes only to the processes that use it: a
/// sample about agent i is written into the partition of i's cloud, and each
/// process reads only the partitions of the agents it uses (a cloud node its
/// agents' poses and its agents' neighbours' predictions; a gateway its
/// agents' commands and poses). Without it every cloud node and gateway
/// would receive every agent's samples: for tools/bench-launch's ring of 300
/// agents on 10 clouds, 12,000 deliveries a step instead of 1,800.
bool routed(SampleKind topic) noexcept;

/// One process's partitions of one routed topic.
struct PartitionPlan {
  std::vector<std::string> writes;  ///< one writer in each
  std::vector<std::string> reads;   ///< its reader reads these
};

struct ProcessPlan {
  ProcessKind kind = ProcessKind::plant;
  std::string name;         ///< the process name of hosts: / launch.vendors (cloud, gateway, ...)
  std::string id;           ///< "<kind>/<name>" ("plant" etc. for the single ones): logs, status
  std::string host;         ///< hosts: entry, else "localhost"
  std::string vendor;       ///< launch.vendors entry, else transport.vendor
  std::vector<int> agents;  ///< a gateway's or a cloud's agents (indices); empty otherwise
  std::vector<SampleKind> reads;   ///< DDS topics it subscribes to
  std::vector<SampleKind> writes;  ///< DDS topics it publishes
  /// Per sample kind (index: SampleKind); only routed kinds are filled.
  std::array<PartitionPlan, kSampleKinds> partitions{};
  int stop_order = 0;  ///< the launcher stops lower orders first
};

struct Topology {
  std::vector<ProcessPlan> processes;
  /// Agent index -> the partition its routed samples are written into:
  /// "smcpc/cloud/<its cloud>".
  std::vector<std::string> agent_partition;
  /// The process of that kind and name, or null.
  const ProcessPlan* find(ProcessKind kind, const std::string& name) const;
};

Topology plan_topology(const config::Scenario& scenario);

/// Every partition of the topology, sorted, each once.
std::vector<std::string> every_partition(const Topology& topology);

/// One DDS match count a process waits for before step 0: for a topic it
/// publishes, every reader of it in the topology (its own included); for a
/// topic it subscribes to, every participant's writer (every process has a
/// writer of every unrouted topic). For a routed topic the counts are per
/// partition: each of its writers is matched by the readers that read that
/// partition, and its reader by every writer in a partition it reads.
struct MatchExpectation {
  SampleKind topic = SampleKind::pose;
  bool readers = true;  ///< true: readers matched by its writer; false: writers by its reader
  int count = 0;
};
std::vector<MatchExpectation> expected_matches(const Topology& topology,
                                               const ProcessPlan& process);

}  // namespace smcpc::runtime
