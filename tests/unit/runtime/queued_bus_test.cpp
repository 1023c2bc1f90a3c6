#include "smcpc/runtime/queued_bus.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "smcpc/transport/inprocess_bus.hpp"

namespace smcpc::runtime {
namespace {

using namespace std::chrono_literals;

TEST(QueuedBus, HandlersRunOnTheDrainingThreadInArrivalOrder) {
  transport::InProcessBus inner;
  QueuedBus bus(inner, 3);
  std::vector<Step> seen;
  std::vector<std::thread::id> threads;
  bus.subscribe(Handler<PoseSample>([&](const PoseSample& p) {
    seen.push_back(p.step);
    threads.push_back(std::this_thread::get_id());
  }));
  std::thread publisher([&] {
    for (Step k : {0, 1, 2, 5, 4}) inner.publish(PoseSample{1, k, 0.0, 0.0, 0.0});
  });
  publisher.join();
  EXPECT_TRUE(seen.empty());  // nothing runs before drain()
  EXPECT_EQ(bus.newest(Topic::pose, 1), -1);
  EXPECT_EQ(bus.drain(), 5u);
  EXPECT_EQ(seen, (std::vector<Step>{0, 1, 2, 5, 4}));
  for (const auto& id : threads) EXPECT_EQ(id, std::this_thread::get_id());
  EXPECT_EQ(bus.newest(Topic::pose, 1), 5);  // the largest, not the last
  EXPECT_EQ(bus.newest(Topic::pose, 0), -1);
  EXPECT_EQ(bus.newest(Topic::pose, 7), -1);  // beyond the scenario's agents
  EXPECT_EQ(bus.newest(Topic::command, 1), -1);
}

TEST(QueuedBus, CompleteThroughWaitsForAResentSampleThatANewerOneOvertook) {
  transport::InProcessBus inner;
  QueuedBus bus(inner, 2);
  bus.expect_from(Topic::command, 1, 2);  // agent 1's first command is stamped a_i = 2
  bus.subscribe(Handler<PredictionSample>([](const PredictionSample&) {}));
  bus.subscribe(Handler<CommandSample>([](const CommandSample&) {}));
  for (Step k : {0, 2}) inner.publish(PredictionSample{0, k, k, {}});
  for (Step k : {3, 2}) inner.publish(CommandSample{1, k, {}});
  bus.drain();
  EXPECT_EQ(bus.newest(Topic::prediction, 0), 2);
  EXPECT_EQ(bus.complete_through(Topic::prediction, 0), 0);  // 1 is not in
  EXPECT_EQ(bus.complete_through(Topic::command, 1), 3);
  EXPECT_EQ(bus.complete_through(Topic::command, 0), -1);
  EXPECT_EQ(bus.complete_through(Topic::prediction, 9), -1);  // beyond the scenario's agents
  inner.publish(PredictionSample{0, 1, 1, {}});
  bus.drain();
  EXPECT_EQ(bus.complete_through(Topic::prediction, 0), 2);
}

TEST(QueuedBus, PublishGoesStraightToTheInnerBus) {
  transport::InProcessBus inner;
  QueuedBus bus(inner, 1);
  int direct = 0;
  inner.subscribe(Handler<CommandSample>([&](const CommandSample&) { ++direct; }));
  bus.publish(CommandSample{0, 3, {1.0, 2.0, 3.0}});
  EXPECT_EQ(direct, 1);
}

TEST(QueuedBus, WaitReturnsOnArrivalOrWakeAndTimesOutOtherwise) {
  transport::InProcessBus inner;
  QueuedBus bus(inner, 1);
  bus.subscribe(Handler<TruthSample>([](const TruthSample&) {}));
  EXPECT_FALSE(bus.wait_for_arrival(20ms));
  std::thread later([&] {
    std::this_thread::sleep_for(20ms);
    inner.publish(TruthSample{0, 9, {}, {}});
  });
  EXPECT_TRUE(bus.wait_for_arrival(10s));
  later.join();
  bus.drain();
  EXPECT_EQ(bus.newest(Topic::truth, 0), 9);
  bus.wake();
  EXPECT_TRUE(bus.wait_for_arrival(10s));
  bus.drain();  // clears the wake
  EXPECT_FALSE(bus.wait_for_arrival(10ms));
}

}  // namespace
}  // namespace smcpc::runtime
