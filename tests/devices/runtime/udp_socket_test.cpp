// The RAII UDP socket on 127.0.0.1: ephemeral ports, round trips with the
// sender's address, bounded waits, truncation, and set-up errors that say
// what failed.

#include "smcpc/devices/udp_socket.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <string>
#include <system_error>
#include <vector>

namespace smcpc::devices {
namespace {

using namespace std::chrono_literals;

TEST(UdpSocket, EphemeralPortRoundTripWithSenderAddress) {
  auto a = UdpSocket::bind("127.0.0.1", 0);
  auto b = UdpSocket::bind("127.0.0.1", 0);
  ASSERT_NE(a.local_port(), 0);
  ASSERT_NE(b.local_port(), 0);
  EXPECT_NE(a.local_port(), b.local_port());
  EXPECT_EQ(a.local_endpoint().address, 0x7F000001u);
  EXPECT_GT(a.receive_buffer_size(), 0);

  const std::vector<std::uint8_t> msg{1, 2, 3, 4, 5};
  ASSERT_TRUE(a.send_to(b.local_endpoint(), msg));
  std::array<std::uint8_t, 64> buf{};
  const auto d = b.receive(buf, 1s);
  ASSERT_TRUE(d.has_value()) << "nothing received on " << to_string(b.local_endpoint());
  EXPECT_EQ(d->size, msg.size());
  EXPECT_FALSE(d->truncated);
  EXPECT_EQ(d->from, a.local_endpoint());
  EXPECT_TRUE(std::equal(msg.begin(), msg.end(), buf.begin()));
  EXPECT_EQ(a.sent(), 1u);
  EXPECT_EQ(b.received(), 1u);
}

TEST(UdpSocket, ReceiveWaitsNoLongerThanItsTimeout) {
  auto s = UdpSocket::bind("127.0.0.1", 0);
  std::array<std::uint8_t, 16> buf{};
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(s.receive(buf, 0ns).has_value());
  EXPECT_FALSE(s.receive(buf, 30ms).has_value());
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(waited, 29ms);
  EXPECT_LT(waited, 2s) << "a 30 ms wait took far longer";
  EXPECT_EQ(s.receive_errors(), 0u);
}

TEST(UdpSocket, LongDatagramIsReportedTruncated) {
  auto a = UdpSocket::bind("127.0.0.1", 0);
  auto b = UdpSocket::bind("127.0.0.1", 0);
  const std::vector<std::uint8_t> msg(100, 0xAB);
  ASSERT_TRUE(a.send_to(b.local_endpoint(), msg));
  std::array<std::uint8_t, 10> buf{};
  const auto d = b.receive(buf, 1s);
  ASSERT_TRUE(d.has_value());
  EXPECT_TRUE(d->truncated);
  EXPECT_EQ(d->size, buf.size());
  EXPECT_EQ(b.truncated(), 1u);
}

TEST(UdpSocket, MovedSocketKeepsWorking) {
  auto a = UdpSocket::bind("127.0.0.1", 0);
  const auto port = a.local_port();
  UdpSocket b = std::move(a);
  EXPECT_EQ(b.local_port(), port);
  auto c = UdpSocket::bind("127.0.0.1", 0);
  const std::array<std::uint8_t, 1> one{7};
  ASSERT_TRUE(c.send_to(b.local_endpoint(), one));
  std::array<std::uint8_t, 4> buf{};
  EXPECT_TRUE(b.receive(buf, 1s).has_value());
}

TEST(UdpSocket, SetupErrorsNameTheAddressAndTheCause) {
  try {
    (void)UdpSocket::bind("localhost", 0);
    ADD_FAILURE() << "a host name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'localhost'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)UdpSocket::bind("127.0.0.1", 70000), std::invalid_argument);
  EXPECT_THROW((void)parse_ipv4("127.0.0.256", 1), std::invalid_argument);

  auto taken = UdpSocket::bind("127.0.0.1", 0);
  try {
    (void)UdpSocket::bind("127.0.0.1", taken.local_port());
    ADD_FAILURE() << "bound a port twice";
  } catch (const std::system_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.code().value(), EADDRINUSE);
    EXPECT_NE(what.find("127.0.0.1:" + std::to_string(taken.local_port())), std::string::npos)
        << what;
    EXPECT_NE(what.find("bind()"), std::string::npos) << what;
  }
}

TEST(UdpSocket, ParseAndPrintEndpoints) {
  const auto e = parse_ipv4("127.0.0.1", 47100);
  EXPECT_EQ(e.address, 0x7F000001u);
  EXPECT_EQ(e.port, 47100);
  EXPECT_EQ(to_string(e), "127.0.0.1:47100");
}

}  // namespace
}  // namespace smcpc::devices
