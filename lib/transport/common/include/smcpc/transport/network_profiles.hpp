#pragma once
// The vendor configurations a participant is created with, made from
// transport.network: the shipped loopback ones (loopback_configs.hpp), or for
// lan ones made here from the resolved interface and peers, so that a
// process sends and listens on that interface only and, with peers,
// discovers by unicast with no multicast at all. docs/transport.md#lan says
// what each setting is for. A user's CYCLONEDDS_URI or
// FASTRTPS_DEFAULT_PROFILES_FILE replaces these, as it does the loopback ones.

#include <optional>
#include <string>

#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::transport {

/// The participant profile of config/dds/fastdds-loopback.xml.
inline constexpr const char* kFastDdsLoopbackProfile = "smcpc_loopback";

/// Participants one host may run in one domain that unicast discovery
/// finds: each vendor probes the well-known ports of this many participant
/// ids on every peer.
inline constexpr int kMaxParticipantsPerHost = 32;

/// Fast DDS XML with a participant profile named `participant_profile`.
std::string fastdds_lan_profiles(const LanOptions& lan, const std::string& participant_profile);

/// Cyclone DDS XML for the participant's domain.
std::string cyclonedds_lan_config(const LanOptions& lan);

/// The shipped loopback configuration, or with `lan` the one made for it.
std::string cyclonedds_config(const std::optional<LanOptions>& lan);

}  // namespace smcpc::transport
