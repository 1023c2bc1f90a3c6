#pragma once
// A small RAII IPv4 UDP socket for the device links (gateways <-> plant or
// the real boards and relays; docs/protocol.md).
//
// Errors by phase: bind() throws std::system_error (with the errno text and
// the address) when the socket cannot be set up; on the per-datagram path
// send_to() and receive() never throw, they count what went wrong and
// remember the last errno. The descriptor is non-blocking: receive() waits
// with poll() for at most the timeout it is given (capped at kMaxWait), so no
// call can hang. Not copyable (one owner per descriptor), movable.
// Single-threaded: one thread sends and receives.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace smcpc::devices {

/// An IPv4 address and UDP port, both in host byte order.
struct Ipv4Endpoint {
  std::uint32_t address = 0;  ///< e.g. 0x7F000001 for 127.0.0.1
  std::uint16_t port = 0;     ///< 0: any (bind), otherwise 1..65535
  friend bool operator==(const Ipv4Endpoint&, const Ipv4Endpoint&) = default;
};

/// "127.0.0.1:47100".
std::string to_string(const Ipv4Endpoint& endpoint);

/// A dotted quad ("127.0.0.1") and a port. No name resolution: the device
/// links are configured by address. Throws std::invalid_argument quoting
/// `host` if it is not a dotted quad, or `port` if it is outside 0..65535.
Ipv4Endpoint parse_ipv4(const std::string& host, int port);

/// One datagram as received.
struct Datagram {
  std::size_t size = 0;    ///< bytes written to the buffer (<= its size)
  Ipv4Endpoint from;       ///< the sender
  bool truncated = false;  ///< the datagram was longer than the buffer (the rest is lost)
};

class UdpSocket {
 public:
  /// Longest wait receive() accepts; longer timeouts are shortened to it.
  static constexpr std::chrono::milliseconds kMaxWait{60'000};
  /// Default SO_RCVBUF request [bytes]: room for thousands of frames, so a
  /// burst is not lost while the owner is busy. The kernel caps the request
  /// at net.core.rmem_max; receive_buffer_size() tells what was granted.
  static constexpr int kDefaultReceiveBuffer = 4 << 20;

  struct Options {
    int receive_buffer = kDefaultReceiveBuffer;  ///< SO_RCVBUF request [bytes], > 0
  };

  /// Binds to host:port (port 0: an ephemeral port, see local_port()).
  /// Throws std::invalid_argument for a malformed address and
  /// std::system_error (errno text, address) when socket(), setsockopt(),
  /// fcntl() or bind() fails.
  static UdpSocket bind(const std::string& host, int port, Options options);
  static UdpSocket bind(const std::string& host, int port) { return bind(host, port, Options{}); }

  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  /// The address actually bound (the ephemeral port resolved).
  const Ipv4Endpoint& local_endpoint() const noexcept { return local_; }
  std::uint16_t local_port() const noexcept { return local_.port; }
  /// SO_RCVBUF as the kernel reports it [bytes] (Linux reports twice the
  /// usable size).
  int receive_buffer_size() const noexcept { return receive_buffer_; }

  /// Sends one datagram. Returns false, and counts a send error, if the
  /// kernel did not take it whole (EAGAIN on a full send buffer included).
  bool send_to(const Ipv4Endpoint& to, std::span<const std::uint8_t> bytes) noexcept;

  /// Waits up to `timeout` (0: do not wait; sub-millisecond waits round up
  /// to 1 ms; capped at kMaxWait) for one datagram and copies it into
  /// `buffer`. std::nullopt when nothing arrived in time or on an error
  /// (counted). Interrupted waits (EINTR) resume with the time left.
  std::optional<Datagram> receive(std::span<std::uint8_t> buffer,
                                  std::chrono::nanoseconds timeout) noexcept;

  std::uint64_t sent() const noexcept { return sent_; }
  std::uint64_t received() const noexcept { return received_; }
  std::uint64_t send_errors() const noexcept { return send_errors_; }
  std::uint64_t receive_errors() const noexcept { return receive_errors_; }
  std::uint64_t truncated() const noexcept { return truncated_; }
  /// errno of the last failed send or receive, 0 if none failed.
  int last_error() const noexcept { return last_error_; }

  int native_handle() const noexcept { return fd_; }

 private:
  UdpSocket(int fd, Ipv4Endpoint local, int receive_buffer) noexcept
      : fd_(fd), local_(local), receive_buffer_(receive_buffer) {}
  void close() noexcept;

  int fd_ = -1;
  Ipv4Endpoint local_;
  int receive_buffer_ = 0;
  std::uint64_t sent_ = 0;
  std::uint64_t received_ = 0;
  std::uint64_t send_errors_ = 0;
  std::uint64_t receive_errors_ = 0;
  std::uint64_t truncated_ = 0;
  int last_error_ = 0;
};

}  // namespace smcpc::devices
