#pragma once
// TopicQos -> Cyclone QoS. Writer and reader of a topic get the same one, so
// offered and requested deadline and liveliness always match.

#include <dds/dds.h>

#include <memory>

#include "smcpc/transport/topics.hpp"

namespace smcpc::transport::cyclonedds {

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

/// Reliable (blocking at most 100 ms) or best effort, volatile, keep-last
/// `depth`, unlimited resources, optional deadline and automatic liveliness.
/// No data representation: XCDR2 would break interop with Fast DDS 2.9.
/// Throws std::invalid_argument for depth < 1 or negative/non-finite periods.
QosPtr make_qos(Topic topic, const TopicQos& q);

}  // namespace smcpc::transport::cyclonedds
