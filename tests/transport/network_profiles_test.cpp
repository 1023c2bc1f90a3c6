// The vendor configurations made for transport.network: lan: the one
// interface's address and nothing else, multicast unless peers are given,
// and this host's own address among the peers (its other participants are
// found the same way). That the vendors load them and discover with them is
// tested by DdsContract.LanWithPeersDiscoversByUnicastOnly and the e2e
// lan-* cases.

#include "smcpc/transport/network_profiles.hpp"

#include <gtest/gtest.h>

#include <string>

namespace smcpc::transport {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

const LanOptions kMulticast{"eth0", "10.1.0.5", {}};
const LanOptions kPeers{"eth0", "10.1.0.5", {"10.1.0.6", "10.1.0.7"}};

TEST(NetworkProfiles, FastDdsUsesTheOneAddressAndUnicastPeersOnlyWhenGiven) {
  const auto multicast = fastdds_lan_profiles(kMulticast, "p0");
  EXPECT_NE(multicast.find("<interfaceWhiteList><address>10.1.0.5</address>"), std::string::npos);
  EXPECT_NE(multicast.find("profile_name=\"p0\""), std::string::npos);
  EXPECT_NE(multicast.find("<useBuiltinTransports>false</useBuiltinTransports>"),
            std::string::npos);  // no shared memory, no other interface
  EXPECT_EQ(multicast.find("initialPeersList"), std::string::npos);
  EXPECT_EQ(multicast.find("127.0.0.1"), std::string::npos);
  const auto peers = fastdds_lan_profiles(kPeers, "p1");
  EXPECT_NE(peers.find("<metatrafficUnicastLocatorList>"), std::string::npos);
  EXPECT_EQ(peers.find("Multicast"), std::string::npos);
  EXPECT_EQ(count(peers, "<locator>"), 4U);  // the metatraffic one and three peers
  EXPECT_EQ(count(peers, "<address>10.1.0.5</address>"), 3U);  // whitelist, locator, own peer
  EXPECT_NE(peers.find("<maxInitialPeersRange>" + std::to_string(kMaxParticipantsPerHost)),
            std::string::npos);
}

TEST(NetworkProfiles, CycloneDdsUsesTheOneAddressAndUnicastPeersOnlyWhenGiven) {
  const auto multicast = cyclonedds_lan_config(kMulticast);
  EXPECT_NE(multicast.find("<NetworkInterface address=\"10.1.0.5\"/>"), std::string::npos);
  EXPECT_NE(multicast.find("<AllowMulticast>true</AllowMulticast>"), std::string::npos);
  EXPECT_EQ(multicast.find("<Peers>"), std::string::npos);
  const auto peers = cyclonedds_lan_config(kPeers);
  EXPECT_NE(peers.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_EQ(count(peers, "<Peer address="), 3U);
  EXPECT_NE(peers.find("<Peer address=\"10.1.0.5\"/>"), std::string::npos);
  EXPECT_NE(peers.find("<MaxAutoParticipantIndex>" + std::to_string(kMaxParticipantsPerHost)),
            std::string::npos);
  // Own address given among the peers: not twice.
  const LanOptions with_own{"eth0", "10.1.0.5", {"10.1.0.5", "10.1.0.6"}};
  EXPECT_EQ(count(cyclonedds_lan_config(with_own), "<Peer address="), 2U);
  EXPECT_EQ(cyclonedds_config(std::nullopt).find("10.1.0.5"), std::string::npos);  // loopback's
  EXPECT_NE(cyclonedds_config(std::nullopt).find("name=\"lo\""), std::string::npos);
}

}  // namespace
}  // namespace smcpc::transport
