#pragma once
// Creating a Fast DDS participant confined like every smcpc process.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <optional>

#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::transport::fastdds {

/// A participant on `domain_id`. With `loopback_only` and no
/// FASTRTPS_DEFAULT_PROFILES_FILE in the environment it uses the shipped
/// profile "smcpc_loopback" (UDPv4 on 127.0.0.1, no shared memory), or with
/// `lan` the profile made for that interface (network_profiles.hpp);
/// otherwise the factory's default profile, the user's file included.
/// `options.security` set: DDS Security on, with its files.
/// `listener` (may be null) gets the participant's callbacks (all of them).
eprosima::fastdds::dds::DomainParticipant* create_participant(
    const DdsOptions& options, eprosima::fastdds::dds::DomainParticipantListener* listener);

}  // namespace smcpc::transport::fastdds
