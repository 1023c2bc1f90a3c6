// Seeded impairments: every decision is a pure function of its key, the loss
// rates and burst lengths are the ones asked for, the extra delays stay in
// their range, the filters select the right links, and newest_usable() is
// what a brute-force scan over the steps says.

#include "smcpc/runtime/impairment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include "smcpc/config/load.hpp"
#include "smcpc/runtime/command_hold.hpp"

namespace smcpc::runtime {
namespace {

using config::Flow;

config::Scenario scenario_with(const std::string& network) {
  const std::string yaml = R"(timing: {duration: 10}
clouds:
  - {name: a, intra_delay: 1, agents: [abs1, abs2, abs3]}
agents:
  - {name: abs1, mass: 1, inertia: 1, sensor_delay: 1, actuator_delay: 1, neighbors: [abs2]}
  - {name: abs2, mass: 1, inertia: 1, sensor_delay: 1, actuator_delay: 1, neighbors: [abs1]}
  - {name: abs3, mass: 1, inertia: 1, sensor_delay: 1, actuator_delay: 1, neighbors: [abs1]}
)";
  return config::load_scenario_from_string(yaml + network, "impair.yaml");
}

TEST(Impairment, TheDrawIsAPureFunctionOfItsKey) {
  const double d = impairment_draw(1, Flow::pose, 0, 0, 5, 0, 0);
  EXPECT_EQ(d, impairment_draw(1, Flow::pose, 0, 0, 5, 0, 0));
  EXPECT_GE(d, 0.0);
  EXPECT_LT(d, 1.0);
  // Each part of the key changes it.
  EXPECT_NE(d, impairment_draw(2, Flow::pose, 0, 0, 5, 0, 0));
  EXPECT_NE(d, impairment_draw(1, Flow::command, 0, 0, 5, 0, 0));
  EXPECT_NE(d, impairment_draw(1, Flow::pose, 1, 0, 5, 0, 0));
  EXPECT_NE(d, impairment_draw(1, Flow::pose, 0, 1, 5, 0, 0));
  EXPECT_NE(d, impairment_draw(1, Flow::pose, 0, 0, 6, 0, 0));
  EXPECT_NE(d, impairment_draw(1, Flow::pose, 0, 0, 5, 1, 0));
  EXPECT_NE(d, impairment_draw(1, Flow::pose, 0, 0, 5, 0, 1));
}

TEST(Impairment, NoEntryIsAPerfectLink) {
  const auto s = scenario_with("");
  LinkImpairment link(s, Flow::prediction, 0, 1);
  EXPECT_TRUE(link.perfect());
  for (Step j = 0; j < 100; ++j) {
    const Delivery d = link.at(j);
    EXPECT_FALSE(d.lost);
    EXPECT_EQ(d.extra, 0);
  }
}

// Over n steps: the share lost and the mean length of a run of losses.
struct LossStats {
  double rate = 0.0;
  double mean_run = 0.0;
};
LossStats measure(LinkImpairment& link, Step n) {
  long lost = 0, runs = 0;
  bool prev = false;
  for (Step j = 0; j < n; ++j) {
    const bool l = link.at(j).lost;
    lost += l ? 1 : 0;
    runs += (l && !prev) ? 1 : 0;
    prev = l;
  }
  return {static_cast<double>(lost) / static_cast<double>(n),
          runs == 0 ? 0.0 : static_cast<double>(lost) / static_cast<double>(runs)};
}

TEST(Impairment, IndependentLossHasItsRate) {
  const auto s = scenario_with("network: {impairments: [{loss: 0.2}]}\n");
  LinkImpairment link(s, Flow::pose, 0, 0);
  const LossStats st = measure(link, 40000);
  // Binomial: the standard deviation of the share is 0.002 here.
  EXPECT_NEAR(st.rate, 0.2, 0.01);
  EXPECT_NEAR(st.mean_run, 1.0 / (1.0 - 0.2), 0.05);  // geometric runs
}

TEST(Impairment, BurstsHaveTheirMeanLengthAndTheSameRate) {
  for (const double burst : {2.0, 4.0}) {
    const auto s = scenario_with(
        "network: {impairments: [{loss: 0.2, burst: " + std::to_string(burst) + "}]}\n");
    LinkImpairment link(s, Flow::pose, 1, 1);
    const LossStats st = measure(link, 200000);
    EXPECT_NEAR(st.rate, 0.2, 0.015) << burst;
    EXPECT_NEAR(st.mean_run, burst, 0.1 * burst) << burst;
  }
}

TEST(Impairment, BurstStateDoesNotDependOnTheOrderOfQuestions) {
  const auto s = scenario_with("network: {impairments: [{loss: 0.3, burst: 3}]}\n");
  LinkImpairment in_order(s, Flow::pose, 0, 0);
  std::vector<bool> want;
  for (Step j = 0; j < 500; ++j) want.push_back(in_order.at(j).lost);
  LinkImpairment backwards(s, Flow::pose, 0, 0);
  for (Step j = 499; j >= 0; --j) {
    EXPECT_EQ(backwards.at(j).lost, want[static_cast<size_t>(j)]) << j;
  }
}

TEST(Impairment, ExtraDelaysStayInRangeAndAdd) {
  const auto s = scenario_with(
      "network: {impairments: [{extra_delay: [1, 3]}, {flow: pose, extra_delay: [2, 2]}]}\n");
  LinkImpairment pose(s, Flow::pose, 0, 0);
  LinkImpairment command(s, Flow::command, 0, 0);
  EXPECT_EQ(pose.max_extra(), 5);
  EXPECT_EQ(command.max_extra(), 3);
  EXPECT_EQ(pose.min_extra(), 3);
  EXPECT_EQ(command.min_extra(), 1);
  std::map<int, int> seen;
  for (Step j = 0; j < 3000; ++j) {
    const Delivery p = pose.at(j);
    EXPECT_FALSE(p.lost);
    ASSERT_GE(p.extra, 3);
    ASSERT_LE(p.extra, 5);
    ++seen[command.at(j).extra];
  }
  ASSERT_EQ(seen.size(), 3U);  // 1, 2, 3: each about a third
  for (const auto& [e, n] : seen) EXPECT_NEAR(n, 1000, 120) << "extra " << e;
}

TEST(Impairment, FiltersSelectTheirLinks) {
  const auto s = scenario_with(R"(network:
  impairments:
    - {flow: prediction, from: [abs1], to: [abs2], loss: 1}
    - {flow: command, from: [abs3], loss: 1}
)");
  EXPECT_TRUE(LinkImpairment(s, Flow::prediction, 0, 1).at(7).lost);
  EXPECT_TRUE(LinkImpairment(s, Flow::prediction, 0, 2).perfect());  // to abs3
  EXPECT_TRUE(LinkImpairment(s, Flow::prediction, 1, 0).perfect());  // from abs2
  EXPECT_TRUE(LinkImpairment(s, Flow::command, 2, 2).at(0).lost);
  EXPECT_TRUE(LinkImpairment(s, Flow::command, 0, 0).perfect());
  EXPECT_TRUE(LinkImpairment(s, Flow::pose, 2, 2).perfect());
}

TEST(Impairment, AnyFlowDecidesEachFlowOnItsOwn) {
  const auto s = scenario_with("network: {impairments: [{loss: 0.5}]}\n");
  LinkImpairment pose(s, Flow::pose, 0, 0);
  LinkImpairment command(s, Flow::command, 0, 0);
  int differ = 0;
  for (Step j = 0; j < 200; ++j) differ += pose.at(j).lost != command.at(j).lost ? 1 : 0;
  EXPECT_GT(differ, 50);
}

TEST(Impairment, SeedsChangeTheDecisions) {
  auto pattern = [](const std::string& seed) {
    LinkImpairment link(scenario_with("network: {seed: " + seed +
                                      ", impairments: [{loss: 0.3, extra_delay: [0, 2]}]}\n"),
                        Flow::pose, 0, 0);
    std::vector<int> out;
    for (Step j = 0; j < 100; ++j) {
      const Delivery d = link.at(j);
      out.push_back(d.lost ? -1 : d.extra);
    }
    return out;
  };
  EXPECT_EQ(pattern("5"), pattern("5"));
  EXPECT_NE(pattern("5"), pattern("6"));
}

TEST(Impairment, NewestUsableIsTheBruteForceAnswer) {
  const auto s =
      scenario_with("network: {impairments: [{loss: 0.4, burst: 2, extra_delay: [0, 3]}]}\n");
  LinkImpairment fast(s, Flow::prediction, 0, 1);
  LinkImpairment slow(s, Flow::prediction, 0, 1);
  const int delay = 2;
  Step used = -1;
  int found = 0;
  for (Step k = 0; k < 400; ++k) {
    std::optional<Step> want;
    for (Step j = k - delay; j > used && j >= 0; --j) {
      const Delivery d = slow.at(j);
      if (!d.lost && j + delay + d.extra <= k) {
        want = j;
        break;
      }
    }
    const auto got = fast.newest_usable(k, delay, used);
    ASSERT_EQ(got, want) << "step " << k;
    if (got) {
      used = *got;
      ++found;
    }
  }
  EXPECT_GT(found, 100);
  // Going back in k starts over and still answers right.
  EXPECT_EQ(fast.newest_usable(10, delay, -1),
            LinkImpairment(s, Flow::prediction, 0, 1).newest_usable(10, delay, -1));
}

TEST(Impairment, EverythingLostNeverBecomesUsable) {
  const auto s = scenario_with("network: {impairments: [{flow: pose, loss: 1}]}\n");
  LinkImpairment link(s, Flow::pose, 0, 0);
  for (Step k = 0; k < 1000; ++k) ASSERT_FALSE(link.newest_usable(k, 1, -1)) << k;
}

// CommandHold with a release step: a newer command that overtakes an older
// one wins, and the older one arriving after it is never applied.
TEST(CommandHoldRelease, ANewerCommandOvertakingAnOlderOneWins) {
  CommandHold hold;
  auto command = [](Step step, double value) {
    return CommandSample{0, step, {value, 0.0, 0.0, value + 1.0, 0.0, 0.0}};
  };
  EXPECT_EQ(hold.push(command(5, 1.0), 9), CommandArrival::queued);  // late by 4
  EXPECT_EQ(hold.push(command(6, 2.0), 6), CommandArrival::queued);  // on time
  EXPECT_EQ(hold.input(5)[0], 0.0);                                  // nothing released yet
  EXPECT_EQ(hold.input(6)[0], 2.0);                                  // 6 is held
  EXPECT_EQ(hold.input(7)[0], 3.0);                                  // its element 1
  EXPECT_EQ(hold.input(9)[0], 3.0);  // 5 released now: older, dropped
  EXPECT_EQ(hold.held_step(), 6);
  EXPECT_EQ(hold.pending(), 0U);
  // Released with its own step by default, as before.
  CommandHold plain;
  plain.push(command(2, 4.0));
  EXPECT_EQ(plain.input(1)[0], 0.0);
  EXPECT_EQ(plain.input(2)[0], 4.0);
}

}  // namespace
}  // namespace smcpc::runtime
