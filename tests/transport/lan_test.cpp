// transport.network: lan on the host a process runs on: the interface is
// found by name, by address or from the default route, and a wrong one is
// refused with the key, the place and what this host has.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "lan.hpp"
#include "smcpc/config/load.hpp"

namespace smcpc::service {
namespace {

const std::vector<HostAddress> kHere{
    {"lo", "127.0.0.1"}, {"eth0", "10.1.0.5"}, {"eth1", "192.0.2.7"}};

std::string refusal(const std::string& wanted, const std::optional<std::string>& route) {
  try {
    resolve_lan(wanted, {}, kHere, route, "run.yaml:3:14");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a refusal of '" << wanted << "'";
  return {};
}

TEST(Lan, TheInterfaceIsFoundByNameByAddressOrFromTheDefaultRoute) {
  const auto by_name = resolve_lan("eth1", {"10.1.0.9"}, kHere, "eth0", "x");
  EXPECT_EQ(by_name.interface, "eth1");
  EXPECT_EQ(by_name.address, "192.0.2.7");
  EXPECT_EQ(by_name.peers, (std::vector<std::string>{"10.1.0.9"}));
  const auto by_address = resolve_lan("10.1.0.5", {}, kHere, std::nullopt, "x");
  EXPECT_EQ(by_address.interface, "eth0");
  EXPECT_EQ(by_address.address, "10.1.0.5");
  const auto by_route = resolve_lan("", {}, kHere, "eth1", "x");
  EXPECT_EQ(by_route.address, "192.0.2.7");
}

TEST(Lan, AWrongInterfaceIsRefusedWithWhatThisHostHas) {
  const auto missing = refusal("eth9", "eth0");
  EXPECT_NE(missing.find("run.yaml:3:14"), std::string::npos) << missing;
  EXPECT_NE(missing.find("transport.interface 'eth9'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("eth0 10.1.0.5"), std::string::npos) << missing;
  const auto address = refusal("10.9.9.9", "eth0");
  EXPECT_NE(address.find("'10.9.9.9'"), std::string::npos) << address;
  const auto no_route = refusal("", std::nullopt);
  EXPECT_NE(no_route.find("no default route"), std::string::npos) << no_route;
  EXPECT_NE(no_route.find("set transport.interface"), std::string::npos) << no_route;
  const auto stale_route = refusal("", "wlan0");  // the route's interface has no address
  EXPECT_NE(stale_route.find("default route's interface 'wlan0'"), std::string::npos);
}

TEST(Lan, ThisHostsLoopbackResolvesAndLoopbackRunsNeedNothing) {
  // Every host has lo with 127.0.0.1 up (the tests run in namespaces too).
  const auto scenario = config::load_scenario_from_string(
      "timing: {duration: 10}\n"
      "transport: {network: lan, interface: lo}\n"
      "clouds: [{name: a, intra_delay: 1, agents: [x]}]\n"
      "agents: [{name: x, mass: 1, inertia: 1, sensor_delay: 0, actuator_delay: 1}]\n",
      "lan.yaml");
  const auto lan = resolve_lan(scenario);
  ASSERT_TRUE(lan.has_value());
  EXPECT_EQ(lan->interface, "lo");
  EXPECT_EQ(lan->address, "127.0.0.1");
  const auto wrong = config::load_scenario_from_string(
      "timing: {duration: 10}\n"
      "transport: {network: lan, interface: no-such-if0}\n"
      "clouds: [{name: a, intra_delay: 1, agents: [x]}]\n"
      "agents: [{name: x, mass: 1, inertia: 1, sensor_delay: 0, actuator_delay: 1}]\n",
      "lan.yaml");
  try {
    resolve_lan(wrong);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lan.yaml:2:38"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(resolve_lan(config::load_scenario_from_string(
                               "timing: {duration: 10}\n"
                               "clouds: [{name: a, intra_delay: 1, agents: [x]}]\n"
                               "agents: [{name: x, mass: 1, inertia: 1, sensor_delay: 0, "
                               "actuator_delay: 1}]\n",
                               "plain.yaml"))
                   .has_value());
}

}  // namespace
}  // namespace smcpc::service
