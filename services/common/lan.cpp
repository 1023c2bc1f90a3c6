#include "lan.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace smcpc::service {

std::vector<HostAddress> host_addresses() {
  std::vector<HostAddress> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  const std::unique_ptr<ifaddrs, void (*)(ifaddrs*)> owner(list, freeifaddrs);
  for (const ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    if ((a->ifa_flags & IFF_UP) == 0) continue;
    sockaddr_in in{};
    std::memcpy(&in, a->ifa_addr, sizeof in);
    char text[INET_ADDRSTRLEN] = {};
    if (inet_ntop(AF_INET, &in.sin_addr, text, sizeof text) == nullptr) continue;
    out.push_back({a->ifa_name, text});
  }
  return out;
}

std::optional<std::string> default_route_interface() {
  // Columns: Iface Destination Gateway Flags ...; the default route has
  // destination 00000000 and the RTF_UP flag (1).
  std::ifstream routes("/proc/net/route");
  std::string line;
  std::getline(routes, line);  // the header
  while (std::getline(routes, line)) {
    std::istringstream fields(line);
    std::string iface, destination, gateway;
    unsigned flags = 0;
    if (!(fields >> iface >> destination >> gateway >> std::hex >> flags)) continue;
    if (destination == "00000000" && (flags & 1U) != 0) return iface;
  }
  return std::nullopt;
}

transport::LanOptions resolve_lan(const std::string& wanted, const std::vector<std::string>& peers,
                                  const std::vector<HostAddress>& here,
                                  const std::optional<std::string>& default_route,
                                  const std::string& where) {
  std::string known;
  for (const auto& h : here) known += (known.empty() ? "" : ", ") + h.interface + " " + h.address;
  if (known.empty()) known = "none with an IPv4 address";
  const std::string name = wanted.empty() ? default_route.value_or("") : wanted;
  if (name.empty()) {
    throw std::invalid_argument(where + ": transport.network is lan and transport.interface is " +
                                "not set, and this host has no default route to take it from; "
                                "set transport.interface (this host has: " +
                                known + ")");
  }
  for (const auto& h : here) {
    if (h.interface == name || h.address == name) return {h.interface, h.address, peers};
  }
  const std::string given = wanted.empty() ? "the default route's interface '" + name + "'"
                                           : "transport.interface '" + name + "'";
  throw std::invalid_argument(where + ": " + given +
                              " is no interface (or IPv4 address) of this host that is up; it "
                              "has: " +
                              known);
}

std::optional<transport::LanOptions> resolve_lan(const config::Scenario& scenario) {
  const auto& t = scenario.transport;
  if (t.network != config::Network::lan) return std::nullopt;
  const std::string where = t.interface_mark.line > 0
                                ? t.interface_mark.source + ":" +
                                      std::to_string(t.interface_mark.line) + ":" +
                                      std::to_string(t.interface_mark.column)
                                : scenario.source;
  return resolve_lan(t.interface, t.peers, host_addresses(), default_route_interface(), where);
}

}  // namespace smcpc::service
