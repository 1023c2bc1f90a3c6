#include "wall_clock.hpp"

#include <atomic>
#include <chrono>

namespace smcpc::service {
namespace {
std::atomic<double> skew_s{0.0};
}  // namespace

double wall_clock_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
             .count() +
         skew_s.load(std::memory_order_relaxed);
}

void set_clock_skew(double seconds) {
  skew_s.store(seconds, std::memory_order_relaxed);
}

double clock_skew() {
  return skew_s.load(std::memory_order_relaxed);
}

}  // namespace smcpc::service
