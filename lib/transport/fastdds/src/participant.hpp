#pragma once
// Creating a Fast DDS participant confined like every smcpc process.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <optional>

#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::transport::fastdds {

/// A participant on `domain_id`. With `loopback_only` and no
/// FASTRTPS_DEFAULT_PROFILES_FILE in the environment it uses the shipped
/// profile "smcpc_loopback" (UDPv4 on 127.0.0.1, no shared memory), or with
/// `lan` the profile made for that interface (network_profiles.hpp);
/// otherwise the factory's default profile, the user's file included.
eprosima::fastdds::dds::DomainParticipant* create_participant(int domain_id, bool loopback_only,
                                                              const std::optional<LanOptions>& lan);

}  // namespace smcpc::transport::fastdds
