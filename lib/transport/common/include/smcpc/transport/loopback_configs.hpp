#pragma once
// The shipped vendor configurations of config/dds/, compiled in at build time
// so that an installed binary needs no path to find them.

#include <string_view>

namespace smcpc::transport {

/// config/dds/fastdds-loopback.xml (participant profile "smcpc_loopback").
std::string_view fastdds_loopback_profile();
/// config/dds/cyclonedds-loopback.xml.
std::string_view cyclonedds_loopback_config();

}  // namespace smcpc::transport
