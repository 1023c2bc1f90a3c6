#pragma once
// Creating a Fast DDS participant confined like every smcpc process.

#include <fastdds/dds/domain/DomainParticipant.hpp>

namespace smcpc::transport::fastdds {

/// A participant on `domain_id`. With `loopback_only` and no
/// FASTRTPS_DEFAULT_PROFILES_FILE in the environment it uses the shipped
/// profile "smcpc_loopback" (UDPv4 on 127.0.0.1, no shared memory);
/// otherwise the factory's default profile, the user's file included.
eprosima::fastdds::dds::DomainParticipant* create_participant(int domain_id, bool loopback_only);

}  // namespace smcpc::transport::fastdds
