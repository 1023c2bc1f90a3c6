#include "smcpc/devices/udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <stdexcept>
#include <system_error>

namespace smcpc::devices {
namespace {

sockaddr_in to_sockaddr(const Ipv4Endpoint& e) noexcept {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  a.sin_addr.s_addr = htonl(e.address);
  return a;
}

Ipv4Endpoint from_sockaddr(const sockaddr_in& a) noexcept {
  return {ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
}

[[noreturn]] void fail(int error, const std::string& what) {
  throw std::system_error(error, std::generic_category(), what);
}

// Closes the descriptor if set-up fails half way.
struct FdGuard {
  int fd;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string to_string(const Ipv4Endpoint& e) {
  return std::to_string((e.address >> 24) & 0xFF) + '.' + std::to_string((e.address >> 16) & 0xFF) +
         '.' + std::to_string((e.address >> 8) & 0xFF) + '.' + std::to_string(e.address & 0xFF) +
         ':' + std::to_string(e.port);
}

Ipv4Endpoint parse_ipv4(const std::string& host, int port) {
  if (port < 0 || port > 65535) {
    throw std::invalid_argument("UDP port " + std::to_string(port) + " for host '" + host +
                                "' is not in 0..65535");
  }
  in_addr addr{};
  if (::inet_pton(AF_INET, host.c_str(), &addr) != 1) {
    throw std::invalid_argument("UDP host '" + host +
                                "' is not an IPv4 dotted quad such as 127.0.0.1");
  }
  return {ntohl(addr.s_addr), static_cast<std::uint16_t>(port)};
}

UdpSocket UdpSocket::bind(const std::string& host, int port, Options options) {
  const Ipv4Endpoint wanted = parse_ipv4(host, port);
  const std::string where = "UDP socket " + to_string(wanted);
  if (options.receive_buffer <= 0) {
    throw std::invalid_argument(where + ": receive_buffer " +
                                std::to_string(options.receive_buffer) + " [bytes] must be > 0");
  }
  FdGuard guard{::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)};
  if (guard.fd < 0) fail(errno, where + ": socket()");
  const int flags = ::fcntl(guard.fd, F_GETFL, 0);
  if (flags < 0 || ::fcntl(guard.fd, F_SETFL, flags | O_NONBLOCK) < 0) {
    fail(errno, where + ": fcntl(O_NONBLOCK)");
  }
  if (::setsockopt(guard.fd, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer,
                   sizeof options.receive_buffer) < 0) {
    fail(errno, where + ": setsockopt(SO_RCVBUF, " + std::to_string(options.receive_buffer) + ")");
  }
  const sockaddr_in a = to_sockaddr(wanted);
  if (::bind(guard.fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) < 0) {
    fail(errno, where + ": bind()");
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  if (::getsockname(guard.fd, reinterpret_cast<sockaddr*>(&bound), &len) < 0) {
    fail(errno, where + ": getsockname()");
  }
  int granted = 0;
  socklen_t glen = sizeof granted;
  if (::getsockopt(guard.fd, SOL_SOCKET, SO_RCVBUF, &granted, &glen) < 0) {
    fail(errno, where + ": getsockopt(SO_RCVBUF)");
  }
  const int fd = guard.fd;
  guard.fd = -1;
  return UdpSocket(fd, from_sockaddr(bound), granted);
}

UdpSocket::UdpSocket(UdpSocket&& o) noexcept
    : fd_(o.fd_),
      local_(o.local_),
      receive_buffer_(o.receive_buffer_),
      sent_(o.sent_),
      received_(o.received_),
      send_errors_(o.send_errors_),
      receive_errors_(o.receive_errors_),
      truncated_(o.truncated_),
      last_error_(o.last_error_) {
  o.fd_ = -1;
}

UdpSocket& UdpSocket::operator=(UdpSocket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    local_ = o.local_;
    receive_buffer_ = o.receive_buffer_;
    sent_ = o.sent_;
    received_ = o.received_;
    send_errors_ = o.send_errors_;
    receive_errors_ = o.receive_errors_;
    truncated_ = o.truncated_;
    last_error_ = o.last_error_;
    o.fd_ = -1;
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  close();
}

void UdpSocket::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool UdpSocket::send_to(const Ipv4Endpoint& to, std::span<const std::uint8_t> bytes) noexcept {
  const sockaddr_in a = to_sockaddr(to);
  ssize_t n = -1;
  // A signal before any byte is sent is the only reason to try again.
  for (int attempt = 0; attempt < 4; ++attempt) {
    n = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                 reinterpret_cast<const sockaddr*>(&a), sizeof a);
    if (n >= 0 || errno != EINTR) break;
  }
  if (n < 0 || static_cast<std::size_t>(n) != bytes.size()) {
    ++send_errors_;
    last_error_ = n < 0 ? errno : EMSGSIZE;
    return false;
  }
  ++sent_;
  return true;
}

std::optional<Datagram> UdpSocket::receive(std::span<std::uint8_t> buffer,
                                           std::chrono::nanoseconds timeout) noexcept {
  using namespace std::chrono;
  timeout = std::clamp<nanoseconds>(timeout, nanoseconds::zero(), kMaxWait);
  const auto deadline = steady_clock::now() + timeout;
  // Bounded: every pass either returns or waits for what is left of the
  // timeout; a signal storm ends after 64 interruptions.
  for (int pass = 0; pass < 64; ++pass) {
    const auto left = duration_cast<nanoseconds>(deadline - steady_clock::now());
    auto wait_ms = duration_cast<milliseconds>(left);
    if (left > nanoseconds::zero() && wait_ms < left) wait_ms += milliseconds(1);  // round up
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::max<long long>(0, wait_ms.count())));
    if (ready < 0) {
      if (errno == EINTR) continue;
      ++receive_errors_;
      last_error_ = errno;
      return std::nullopt;
    }
    if (ready == 0) return std::nullopt;  // timed out
    sockaddr_in from{};
    socklen_t len = sizeof from;
    // MSG_TRUNC: the return value is the datagram's real length.
    const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) {
      if (errno == EINTR) continue;
      // Readable but nothing to read: another reader, or a datagram the
      // kernel discarded (bad UDP checksum). Not an error; wait again.
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        if (steady_clock::now() >= deadline) return std::nullopt;
        continue;
      }
      ++receive_errors_;
      last_error_ = errno;
      return std::nullopt;
    }
    Datagram d;
    d.from = from_sockaddr(from);
    d.truncated = static_cast<std::size_t>(n) > buffer.size();
    d.size = std::min(static_cast<std::size_t>(n), buffer.size());
    ++received_;
    if (d.truncated) ++truncated_;
    return d;
  }
  return std::nullopt;
}

}  // namespace smcpc::devices
