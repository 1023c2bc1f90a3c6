#include "qos.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace smcpc::transport::cyclonedds {
namespace {

dds_duration_t seconds(Topic topic, const char* what, double s) {
  if (!std::isfinite(s) || s < 0.0 || s > 1e9) {
    throw std::invalid_argument("cyclonedds: topic '" + std::string(topic_key(topic)) +
                                "': " + what + " of " + std::to_string(s) + " s");
  }
  return static_cast<dds_duration_t>(std::llround(s * 1e9));
}

}  // namespace

QosPtr make_qos(Topic topic, const TopicQos& q) {
  if (q.depth < 1) {
    throw std::invalid_argument("cyclonedds: topic '" + std::string(topic_key(topic)) +
                                "': history depth " + std::to_string(q.depth) + " < 1");
  }
  const dds_duration_t deadline = seconds(topic, "deadline", q.deadline_s);
  const dds_duration_t lease = seconds(topic, "liveliness lease", q.liveliness_s);

  QosPtr qos(dds_create_qos());
  if (q.reliable) {
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  } else {
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_durability(qos.get(),
                      q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, q.depth);
  // What a transient-local writer keeps for late readers is its durability
  // service's history (depth 1 by default), not its own: make it the same.
  if (q.transient_local) {
    dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, q.depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  dds_qset_resource_limits(qos.get(), DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                           DDS_LENGTH_UNLIMITED);
  if (deadline > 0) dds_qset_deadline(qos.get(), deadline);
  if (lease > 0) dds_qset_liveliness(qos.get(), DDS_LIVELINESS_AUTOMATIC, lease);
  return qos;
}

}  // namespace smcpc::transport::cyclonedds
