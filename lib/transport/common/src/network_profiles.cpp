#include "smcpc/transport/network_profiles.hpp"

#include <algorithm>
#include <vector>

#include "smcpc/transport/loopback_configs.hpp"

namespace smcpc::transport {
namespace {

// The peers discovery goes to. This host's own address is one of them: the
// other participants of the domain on this host are found the same way.
std::vector<std::string> discovery_peers(const LanOptions& lan) {
  std::vector<std::string> peers = lan.peers;
  if (std::find(peers.begin(), peers.end(), lan.address) == peers.end()) {
    peers.push_back(lan.address);
  }
  return peers;
}

}  // namespace

std::string fastdds_lan_profiles(const LanOptions& lan, const std::string& participant_profile) {
  const bool unicast = !lan.peers.empty();
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<profiles xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
      "  <transport_descriptors>\n"
      "    <transport_descriptor>\n"
      "      <transport_id>" +
      participant_profile +
      "_udp</transport_id>\n"
      "      <type>UDPv4</type>\n"
      "      <sendBufferSize>4194304</sendBufferSize>\n"
      "      <receiveBufferSize>4194304</receiveBufferSize>\n";
  if (unicast) {
    // Initial peers are probed at the ports of participant ids 0..range-1.
    x += "      <maxInitialPeersRange>" + std::to_string(kMaxParticipantsPerHost) +
         "</maxInitialPeersRange>\n";
  }
  x += "      <interfaceWhiteList><address>" + lan.address +
       "</address></interfaceWhiteList>\n"
       "    </transport_descriptor>\n"
       "  </transport_descriptors>\n"
       "  <participant profile_name=\"" +
       participant_profile +
       "\">\n"
       "    <rtps>\n";
  if (unicast) {
    // An explicit metatraffic unicast list and no multicast one: no
    // multicast locator at all; discovery goes to the initial peers.
    x += "      <builtin>\n"
         "        <metatrafficUnicastLocatorList>\n"
         "          <locator><udpv4><address>" +
         lan.address +
         "</address></udpv4></locator>\n"
         "        </metatrafficUnicastLocatorList>\n"
         "        <initialPeersList>\n";
    for (const auto& p : discovery_peers(lan)) {
      x += "          <locator><udpv4><address>" + p + "</address></udpv4></locator>\n";
    }
    x += "        </initialPeersList>\n"
         "      </builtin>\n";
  }
  x += "      <userTransports><transport_id>" + participant_profile +
       "_udp</transport_id></userTransports>\n"
       "      <useBuiltinTransports>false</useBuiltinTransports>\n"
       "    </rtps>\n"
       "  </participant>\n"
       "</profiles>\n";
  return x;
}

std::string cyclonedds_lan_config(const LanOptions& lan) {
  const bool unicast = !lan.peers.empty();
  std::string x =
      "<CycloneDDS xmlns=\"https://cdds.io/config\">\n"
      "  <Domain id=\"any\">\n"
      "    <General>\n"
      "      <Interfaces><NetworkInterface address=\"" +
      lan.address +
      "\"/></Interfaces>\n"
      "      <AllowMulticast>" +
      (unicast ? "false" : "true") +
      "</AllowMulticast>\n"
      "    </General>\n";
  if (unicast) {
    // Each participant takes the first free index and probes every peer at
    // the ports of indices 0..max. Cyclone DDS 0.10 starts at most `max`
    // participants per host with it (not max + 1, fixed only after 0.10).
    x += "    <Discovery>\n"
         "      <ParticipantIndex>auto</ParticipantIndex>\n"
         "      <MaxAutoParticipantIndex>" +
         std::to_string(kMaxParticipantsPerHost) +
         "</MaxAutoParticipantIndex>\n"
         "      <Peers>\n";
    for (const auto& p : discovery_peers(lan)) x += "        <Peer address=\"" + p + "\"/>\n";
    x += "      </Peers>\n"
         "    </Discovery>\n";
  }
  x += "  </Domain>\n"
       "</CycloneDDS>\n";
  return x;
}

std::string cyclonedds_config(const std::optional<LanOptions>& lan) {
  return lan ? cyclonedds_lan_config(*lan) : std::string(cyclonedds_loopback_config());
}

}  // namespace smcpc::transport
