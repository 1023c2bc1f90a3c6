// The per-step calls allocate nothing once their outputs are sized: every
// global operator new in this binary is counted.

#include <gtest/gtest.h>

#include "counting_new.hpp"

#include <vector>

#include "smcpc/devices/allocation.hpp"
#include "smcpc/devices/measurement.hpp"
#include "smcpc/devices/pulses.hpp"
#include "smcpc/devices/table.hpp"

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
  const long before = smcpc::test::allocations();
  for (int k = 0; k < 100; ++k) {
    // In reach and out of reach (saturation path).
    const double scale = k % 2 == 0 ? 0.5 : 4.0;
    alloc.allocate({scale * 0.2, -scale * 0.1, scale * 0.02}, s.phi, r);
    modulate_pulses(r.valve_force, alloc.layout(), 0.2, p);
    s = plant.advance(s, p);
    (void)vicon.measure(s);
  }
  EXPECT_EQ(smcpc::test::allocations() - before, 0);
}

}  // namespace
}  // namespace smcpc::devices
