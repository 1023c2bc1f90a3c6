#pragma once
// The Fast DDS backend of the bus contract. No Fast DDS header is visible
// from here: the participant, topics, writers, readers and generated types
// live in this backend's sources.

#include <memory>

#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::transport {

/// A bus on one DDS domain through Fast DDS 2.x. Throws std::invalid_argument
/// for a domain id outside 0..232 and std::runtime_error when Fast DDS cannot
/// create an entity.
std::unique_ptr<DdsBus> make_fastdds_bus(const DdsOptions& options);

}  // namespace smcpc::transport
