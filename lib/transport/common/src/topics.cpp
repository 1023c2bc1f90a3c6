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
  p[Topic::truth].transient_local = true;
  return p;
}

}  // namespace smcpc::transport
