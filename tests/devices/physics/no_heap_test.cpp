// The per-step calls allocate nothing once their outputs are sized: every
// global operator new in this binary is counted.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "smcpc/devices/allocation.hpp"
#include "smcpc/devices/measurement.hpp"
#include "smcpc/devices/pulses.hpp"
#include "smcpc/devices/table.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace smcpc::devices {
namespace {

TEST(Physics, PerStepCallsDoNotAllocate) {
  const Allocator alloc(paper_layout());
  TableDisturbance d;
  d.random_force_sigma = 0.01;
  TablePlant plant(TableParameters{}, d);
  ViconModel vicon({1e-3, 1e-3, 1e-3, 0.1, 3});
  AllocationResult r;
  ValvePulses p;
  alloc.allocate({0.1, 0.05, 0.01}, 0.2, r);  // sizes the outputs
  modulate_pulses(r.valve_force, alloc.layout(), 0.2, p);
  BodyState s;
  const long before = g_allocations.load();
  for (int k = 0; k < 100; ++k) {
    // In reach and out of reach (saturation path).
    const double scale = k % 2 == 0 ? 0.5 : 4.0;
    alloc.allocate({scale * 0.2, -scale * 0.1, scale * 0.02}, s.phi, r);
    modulate_pulses(r.valve_force, alloc.layout(), 0.2, p);
    s = plant.advance(s, p);
    (void)vicon.measure(s);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace smcpc::devices
