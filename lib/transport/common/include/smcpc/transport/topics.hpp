#pragma once
// Topic naming and per-topic QoS, once for every DDS backend.
//
// Naming scheme: one DDS topic per sample type, "smcpc_<type>", carrying
// every agent (samples are keyed by agent, so discovery does not grow with
// the number of agents). Type names on the wire are "smcpc::msg::<Type>",
// which both fastddsgen and idlc produce from the IDL modules.

#include <array>
#include <string_view>

#include "smcpc/bus/topics.hpp"

namespace smcpc::transport {

// The topics themselves are the bus's (smcpc/bus/topics.hpp).
using bus::Topic;

/// The DDS topic name: "smcpc_" and the topic's key, e.g. "smcpc_pose".
std::string_view topic_name(Topic t);

/// QoS of one topic. Reliable, volatile, keep-last by default; the status
/// topic also carries a deadline and an automatic liveliness lease, and the
/// truth topic is transient-local (a recorder that starts late, or again
/// after a crash, is sent the writer's history: the whole run, with the
/// depth service::dds_options gives it).
struct TopicQos {
  bool reliable = true;
  bool transient_local = false;  ///< false: volatile
  int depth = 16;                ///< keep-last history depth [samples], >= 1
  double deadline_s = 0.0;       ///< 0: none; else the longest gap between samples of a key [s]
  double liveliness_s = 0.0;     ///< 0: none; else the automatic liveliness lease [s]
};

struct QosPolicy {
  bus::PerTopic<TopicQos> topics{};
  double heartbeat_s = 0.05;  ///< Fast DDS reliable-writer heartbeat period [s]

  TopicQos& operator[](Topic t) { return topics[t]; }
  const TopicQos& operator[](Topic t) const { return topics[t]; }

  /// Reliable, volatile, keep-last `depth` everywhere; status with a 1 s
  /// deadline and a 2 s liveliness lease; truth transient-local.
  static QosPolicy defaults(int depth = 16);
};

}  // namespace smcpc::transport
