#include "smcpc/runtime/step_arrivals.hpp"

#include <gtest/gtest.h>

namespace smcpc::runtime {
namespace {

TEST(StepArrivals, CompleteOnlyUpToTheFirstGap) {
  StepArrivals s;
  EXPECT_EQ(s.complete_through(), -1);
  EXPECT_EQ(s.newest(), -1);
  for (Step k : {0, 1, 3, 4}) s.arrived(k);
  EXPECT_EQ(s.complete_through(), 1);  // 2 is missing, whatever came after it
  EXPECT_EQ(s.newest(), 4);
  s.arrived(2);  // resent late: 3 and 4 follow on
  EXPECT_EQ(s.complete_through(), 4);
  EXPECT_EQ(s.gaps_given_up(), 0);
}

TEST(StepArrivals, StartsAtTheStreamsFirstStepAndIgnoresRepeats) {
  StepArrivals s(3);  // a command stream with a_i = 3
  EXPECT_EQ(s.complete_through(), 2);
  s.arrived(1);  // before the first: not a gap filler
  EXPECT_EQ(s.complete_through(), 2);
  s.arrived(4);
  s.arrived(4);
  EXPECT_EQ(s.complete_through(), 2);
  s.arrived(3);
  EXPECT_EQ(s.complete_through(), 4);
  s.arrived(3);
  s.arrived(6);
  s.arrived(6);
  s.arrived(5);
  EXPECT_EQ(s.complete_through(), 6);
}

TEST(StepArrivals, ReversedArrivalCompletesAtTheLastOne) {
  StepArrivals s;
  for (Step k = 50; k >= 1; --k) {
    s.arrived(k);
    EXPECT_EQ(s.complete_through(), -1);
  }
  s.arrived(0);
  EXPECT_EQ(s.complete_through(), 50);
}

TEST(StepArrivals, AGapNeverFilledIsGivenUpAfterTheLimitAndCounted) {
  StepArrivals s;
  s.arrived(0);
  const auto ahead = static_cast<Step>(StepArrivals::kMaxAhead);
  for (Step k = 2; k < 2 + ahead; ++k) s.arrived(k);  // 1 never comes
  EXPECT_EQ(s.complete_through(), 0);
  EXPECT_EQ(s.gaps_given_up(), 0);
  s.arrived(2 + ahead);  // one more than may wait
  EXPECT_EQ(s.complete_through(), 2 + ahead);
  EXPECT_EQ(s.gaps_given_up(), 1);
  s.arrived(1);  // too late now: ignored
  EXPECT_EQ(s.complete_through(), 2 + ahead);
}

}  // namespace
}  // namespace smcpc::runtime
