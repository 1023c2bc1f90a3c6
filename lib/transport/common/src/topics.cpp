#include "smcpc/transport/topics.hpp"

namespace smcpc::transport {

std::string_view topic_name(Topic t) {
  switch (t) {
    case Topic::pose:
      return "smcpc_pose";
    case Topic::prediction:
      return "smcpc_prediction";
    case Topic::command:
      return "smcpc_command";
    case Topic::actuation:
      return "smcpc_actuation";
    case Topic::truth:
      return "smcpc_truth";
    case Topic::status:
      return "smcpc_status";
  }
  return "smcpc_unknown";
}

std::string_view topic_key(Topic t) {
  return topic_name(t).substr(6);
}

QosPolicy QosPolicy::defaults(int depth) {
  QosPolicy p;
  for (auto& q : p.topics) q.depth = depth;
  p[Topic::status].deadline_s = 1.0;
  p[Topic::status].liveliness_s = 2.0;
  return p;
}

}  // namespace smcpc::transport
