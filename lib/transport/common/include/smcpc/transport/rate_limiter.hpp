#pragma once
// Counting events that may happen every step (failed writes, failing
// handlers, unroutable samples) while logging at most one line a second
// about them. Shared by DdsBus and the backends.

#include <atomic>
#include <chrono>
#include <cstdint>

namespace smcpc::transport {

class RateLimiter {
 public:
  /// Counts one event. Returns the number of events since the last report
  /// when a report is due (the first event, then at most once a second),
  /// else 0.
  std::uint64_t tick() {
    const std::uint64_t n = total_.fetch_add(1, std::memory_order_relaxed) + 1;
    const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::steady_clock::now().time_since_epoch())
                                 .count();
    std::int64_t last = last_ns_.load(std::memory_order_relaxed);
    if (last != 0 && now - last < 1'000'000'000) return 0;
    // Of several threads due at once, only one reports.
    if (!last_ns_.compare_exchange_strong(last, now, std::memory_order_relaxed)) return 0;
    return n - reported_.exchange(n, std::memory_order_relaxed);
  }
  std::uint64_t total() const { return total_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint64_t> total_{0};
  std::atomic<std::uint64_t> reported_{0};
  std::atomic<std::int64_t> last_ns_{0};
};

}  // namespace smcpc::transport
