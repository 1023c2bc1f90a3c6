#include "handshake_failures.hpp"

#include <dds/ddsrt/log.h>

#include <array>
#include <atomic>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <string_view>

namespace smcpc::transport::cyclonedds {
namespace {

// DDS domain ids are 0..232 (the RTPS port formula); Cyclone's global
// messages, of no domain, are not counted.
constexpr std::size_t kDomains = 233;
std::array<std::atomic<std::uint64_t>, kDomains> failures{};

bool is_handshake_failure(const dds_log_data_t* d) {
  if ((d->priority & DDS_LC_WARNING) == 0 || d->file == nullptr || d->message == nullptr) {
    return false;
  }
  const std::string_view file(d->file);
  const std::string_view message(d->message, d->size);
  return file.ends_with("ddsi_handshake.c") && message.find(" failed") != std::string_view::npos;
}

// The domain of a message, from its header ("<time> [<domain>] <thread>:";
// "[]" for Cyclone's global messages). The header, not `domid`, which
// Cyclone 0.10 leaves unset on the way to a sink.
std::optional<std::size_t> domain_of(const dds_log_data_t* d) {
  const std::string_view header(d->message - d->hdrsize, d->hdrsize);
  const auto open = header.find('[');
  const auto close = header.find(']', open == std::string_view::npos ? 0 : open);
  if (open == std::string_view::npos || close == std::string_view::npos || close == open + 1) {
    return std::nullopt;
  }
  std::size_t id = 0;
  const char* first = header.data() + open + 1;
  const char* last = header.data() + close;
  const auto [end, error] = std::from_chars(first, last, id);
  if (error != std::errc() || end != last || id >= kDomains) return std::nullopt;
  return id;
}

void sink(void*, const dds_log_data_t* d) {
  if (is_handshake_failure(d)) {
    if (const auto domain = domain_of(d)) {
      failures[*domain].fetch_add(1, std::memory_order_relaxed);
    }
  }
  // What the default sink does: the whole line (header before `message`,
  // and its newline after `size`) to stderr.
  std::fwrite(d->message - d->hdrsize, 1, d->hdrsize + d->size + 1, stderr);
  std::fflush(stderr);
}

}  // namespace

void count_handshake_failures() {
  static std::once_flag once;
  std::call_once(once, [] { dds_set_log_sink(&sink, nullptr); });
}

std::uint64_t handshake_failures(int domain_id) {
  if (domain_id < 0 || static_cast<std::size_t>(domain_id) >= kDomains) return 0;
  return failures[static_cast<std::size_t>(domain_id)].load(std::memory_order_relaxed);
}

}  // namespace smcpc::transport::cyclonedds
