#pragma once
// transport.network: lan, made concrete on the host a process runs on: the
// interface named by transport.interface (by name or by one of its IPv4
// addresses) or, when none is named, the one of the default route, with its
// IPv4 address. The scenario parser cannot know this host's interfaces, so
// the launcher (before it starts anything) and every process (before its
// participant) ask here, and a bad value is refused with the key and why.

#include <optional>
#include <string>
#include <vector>

#include "smcpc/config/scenario.hpp"
#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::service {

/// One IPv4 address of one interface of this host.
struct HostAddress {
  std::string interface;
  std::string address;
};

/// This host's interfaces that are up, with their IPv4 addresses.
std::vector<HostAddress> host_addresses();

/// The interface of the default route (from /proc/net/route), if any.
std::optional<std::string> default_route_interface();

/// std::nullopt on loopback; the resolved LAN settings otherwise. Throws
/// std::invalid_argument naming the file, transport.interface and the
/// interfaces this host has, when the interface does not exist here, has
/// no IPv4 address, or none was named and there is no default route.
std::optional<transport::LanOptions> resolve_lan(const config::Scenario& scenario);

/// The same from explicit parts (the tests give their own host's list).
transport::LanOptions resolve_lan(const std::string& wanted, const std::vector<std::string>& peers,
                                  const std::vector<HostAddress>& here,
                                  const std::optional<std::string>& default_route,
                                  const std::string& where);

}  // namespace smcpc::service
