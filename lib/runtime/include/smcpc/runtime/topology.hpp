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

/// Realtime: where in the period T each kind of process steps, as a fraction
/// of T (step k is due at epoch + (k + offset) T). Ordered so that, on one
/// machine, what one process produces for step k has arrived when the next
/// consumes it:
///   plant             0     integrates period k-1 with the valve frame of
///                           k-1, then captures y(k)
///   actuator gateway  1/4   sends the valve frame of step k (its command
///                           was computed a_i >= 1 steps earlier)
///   sensor gateway    1/2   publishes the pose of step k
///   cloud node        3/4   computes step k from what has arrived
///   recorder          none  it keeps no clock; it records what comes (0)
constexpr double tick_offset(ProcessKind kind) noexcept {
  switch (kind) {
    case ProcessKind::plant:
      return 0.0;
    case ProcessKind::actuator_gateway:
      return 0.25;
    case ProcessKind::sensor_gateway:
      return 0.5;
    case ProcessKind::cloud_node:
      return 0.75;
    case ProcessKind::recorder:
      return 0.0;
  }
  return 0.0;
}

/// Routing of the per-agent topics (pose, prediction, command) by DDS
/// partition, so that a sample goes only to the processes that use it: a
/// sample about agent i is written into the partition of i's cloud, and each
/// process reads only the partitions of the agents it uses (a cloud node its
/// agents' poses and its agents' neighbours' predictions; a gateway its
/// agents' commands and poses). Without it every cloud node and gateway
/// would receive every agent's samples: for tools/bench-launch's ring of 300
/// agents on 10 clouds, 12,000 deliveries a step instead of 1,800.
bool routed(Topic topic) noexcept;

/// One process's partitions of one routed topic.
struct PartitionPlan {
  std::vector<std::string> writes;  ///< one writer in each
  std::vector<std::string> reads;   ///< its reader reads these
};

struct ProcessPlan {
  ProcessKind kind = ProcessKind::plant;
  std::string name;           ///< the process name of hosts: / launch.vendors (cloud, gateway, ...)
  std::string id;             ///< "<kind>/<name>" ("plant" etc. for the single ones): logs, status
  std::string host;           ///< hosts: entry, else "localhost"
  std::string vendor;         ///< launch.vendors entry, else transport.vendor
  std::vector<int> agents;    ///< a gateway's or a cloud's agents (indices); empty otherwise
  std::vector<Topic> reads;   ///< DDS topics it subscribes to
  std::vector<Topic> writes;  ///< DDS topics it publishes
  /// Per sample kind (index: Topic); only routed kinds are filled.
  std::array<PartitionPlan, bus::kTopicCount> partitions{};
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
/// topic it subscribes to, the writer of every process that publishes it
/// (a process has writers of what it publishes only, DdsOptions::writes).
/// For a routed topic the counts are per
/// partition: each of its writers is matched by the readers that read that
/// partition, and its reader by every writer in a partition it reads.
struct MatchExpectation {
  Topic topic = Topic::pose;
  bool readers = true;  ///< true: readers matched by its writer; false: writers by its reader
  int count = 0;
};
std::vector<MatchExpectation> expected_matches(const Topology& topology,
                                               const ProcessPlan& process);

}  // namespace smcpc::runtime
