#include "smcpc/transport/topics.hpp"

#include <array>
#include <string>

namespace smcpc::transport {

std::string_view topic_name(Topic t) {
  static const std::array<std::string, bus::kTopicCount> names = [] {
    std::array<std::string, bus::kTopicCount> n;
    for (Topic topic : bus::kTopics)
      n[bus::index(topic)] = "smcpc_" + std::string(bus::topic_key(topic));
    return n;
  }();
  return names[bus::index(t)];
}

QosPolicy QosPolicy::defaults(int depth) {
  QosPolicy p;
  for (auto& q : p.topics) q.depth = depth;
  p[Topic::status].deadline_s = 1.0;
  p[Topic::status].liveliness_s = 2.0;
  // Transient-local wherever a sample is needed again: a reader of another
  // vendor that missed a writer's first heartbeat would otherwise start its
  // session at that heartbeat and never ask for what was lost before it
  // (Cyclone DDS reading Fast DDS, docs/transport.md#durability). Status
  // is news, not history.
  for (Topic t : {Topic::pose, Topic::prediction, Topic::command, Topic::actuation, Topic::truth})
    p[t].transient_local = true;
  return p;
}

}  // namespace smcpc::transport
