// The bus contract, one suite instantiated once per backend this build has
// (inprocess, fastdds, cyclonedds): typed round trip of every topic type,
// keyed instances, ordering and no loss, history depth, late joiners, two
// writers for one key, orderly shutdown. Every DDS test has its own domain
// id so that `ctest -j2` cannot cross-talk, and every wait has a timeout.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <set>
#include <thread>

#include "dds_options.hpp"
#include "smcpc/config/load.hpp"
#include "smcpc/transport/factory.hpp"

namespace smcpc::transport {
namespace {

using namespace std::chrono_literals;
using bus::Step;

constexpr auto kMatchTimeout = 20s;
constexpr auto kDataTimeout = 20s;

// Samples collected by a handler, with a bounded wait for a count.
template <typename T>
class Inbox {
 public:
  void push(const T& s) {
    std::lock_guard<std::mutex> lock(m_);
    items_.push_back(s);
    cv_.notify_all();
  }
  bool wait_for(std::size_t n, std::chrono::milliseconds timeout = kDataTimeout) {
    std::unique_lock<std::mutex> lock(m_);
    return cv_.wait_for(lock, timeout, [&] { return items_.size() >= n; });
  }
  std::vector<T> items() {
    std::lock_guard<std::mutex> lock(m_);
    return items_;
  }
  std::size_t size() {
    std::lock_guard<std::mutex> lock(m_);
    return items_.size();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<T> items_;
};

class BusContract : public ::testing::TestWithParam<std::string> {
 protected:
  bool dds() const { return GetParam() != "inprocess"; }

  // A distinct DDS domain per test and vendor (ports 7400 + 250 d, d <= 232).
  // A fixed offset per vendor, whatever the build has, so that two builds
  // running at once cannot meet either.
  int domain(int test_index) const {
    const int v = GetParam() == "fastdds" ? 1 : GetParam() == "cyclonedds" ? 2 : 0;
    return 100 + 3 * test_index + v;
  }

  DdsOptions options(int test_index, int depth = 16) const {
    DdsOptions o;
    o.domain_id = domain(test_index);
    o.qos = QosPolicy::defaults(depth);
    o.limits.agent_count = 1000;
    return o;
  }

  // The in-process bus is one object shared by writer and reader; DDS gets
  // two participants so that samples really cross the middleware.
  struct Pair {
    std::unique_ptr<bus::Bus> own_writer;
    std::unique_ptr<bus::Bus> own_reader;
    bus::Bus* writer = nullptr;
    bus::Bus* reader = nullptr;
  };
  Pair make_pair(const DdsOptions& o) const {
    Pair p;
    p.own_writer = make_bus(GetParam(), o);
    p.writer = p.own_writer.get();
    if (dds()) {
      p.own_reader = make_bus(GetParam(), o);
      p.reader = p.own_reader.get();
    } else {
      p.reader = p.writer;
    }
    return p;
  }

  // Matching is asymmetric: the writer may see the reader before the reader
  // knows the writer, and a volatile reader loses what comes in between. So
  // wait on both sides: the writer has a reader, the reader has `writers`.
  void wait_matched(bus::Bus* writer, bus::Bus* reader, Topic t, int writers = 1) const {
    if (!dds()) return;
    auto* w = dynamic_cast<DdsBus*>(writer);
    auto* r = dynamic_cast<DdsBus*>(reader);
    ASSERT_NE(w, nullptr);
    ASSERT_NE(r, nullptr);
    ASSERT_TRUE(w->wait_for_readers(t, 1, kMatchTimeout))
        << GetParam() << ": no reader matched topic " << topic_name(t) << " within "
        << kMatchTimeout.count() << " s";
    // The reader's own participant has a writer of every topic, which matches too.
    ASSERT_TRUE(r->wait_for_writers(t, writers + 1, kMatchTimeout))
        << GetParam() << ": the reader of " << topic_name(t) << " did not see " << writers
        << " writer(s) within " << kMatchTimeout.count() << " s";
  }
};

bus::PredictionSample prediction(std::uint32_t agent, Step step) {
  bus::PredictionSample p{agent, step, step + 2, {}};
  for (int i = 0; i < 18; ++i) p.rows.push_back(0.1 * i + static_cast<double>(step) * 1e-3 + 1e-17);
  return p;
}

TEST_P(BusContract, EveryTopicTypeRoundTripsWithExactValues) {
  auto pair = make_pair(options(0));
  Inbox<bus::PoseSample> poses;
  Inbox<bus::PredictionSample> predictions;
  Inbox<bus::CommandSample> commands;
  Inbox<bus::ActuationSample> actuations;
  Inbox<bus::TruthSample> truths;
  Inbox<bus::StatusSample> statuses;
  pair.reader->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { poses.push(s); }));
  pair.reader->subscribe(
      bus::Handler<bus::PredictionSample>([&](const auto& s) { predictions.push(s); }));
  pair.reader->subscribe(
      bus::Handler<bus::CommandSample>([&](const auto& s) { commands.push(s); }));
  pair.reader->subscribe(
      bus::Handler<bus::ActuationSample>([&](const auto& s) { actuations.push(s); }));
  pair.reader->subscribe(bus::Handler<bus::TruthSample>([&](const auto& s) { truths.push(s); }));
  pair.reader->subscribe(bus::Handler<bus::StatusSample>([&](const auto& s) { statuses.push(s); }));
  for (Topic t : bus::kTopics) wait_matched(pair.writer, pair.reader, t);

  const bus::PoseSample pose{7, 123456789012LL, 0.7000000000000001, -2.2100000000000004,
                             0.0942477796076938};
  const auto pred = prediction(3, 42);
  const bus::CommandSample cmd{
      2, 43, {0.1, -0.2, 0.003, 0.4, -0.5, 0.006, 5e-324, -0.0, 1.7976931348623157e308}};
  const bus::ActuationSample act{1, 44, 0.25, -0.125, 0.075};
  const bus::TruthSample truth{0, 45, {1, 2, 3, 4, 5, 6}, {0.1, 0.2, 0.3}};
  bus::StatusSample status{
      "cloud-node/cloud-a", 46, bus::StatusSample::State::running, 1, 2, 3, 1.5e-4, 1.7e9,
      std::string(64, 'r')};  // the longest run id
  status.sent_s = 1797551208.780203;
  status.clock_readings = {{std::string(128, 'p'), 4.25e-4}, {"recorder", -0.0493}};
  status.clock_offset_s = -0.0125;
  status.clock_offset_error_s = 3.5e-4;
  pair.writer->publish(pose);
  pair.writer->publish(pred);
  pair.writer->publish(cmd);
  pair.writer->publish(act);
  pair.writer->publish(truth);
  pair.writer->publish(status);

  ASSERT_TRUE(poses.wait_for(1) && predictions.wait_for(1) && commands.wait_for(1) &&
              actuations.wait_for(1) && truths.wait_for(1) && statuses.wait_for(1))
      << GetParam() << ": not every type arrived";
  const auto p = poses.items().front();
  EXPECT_EQ(p.agent, pose.agent);
  EXPECT_EQ(p.step, pose.step);
  EXPECT_EQ(p.x, pose.x);
  EXPECT_EQ(p.y, pose.y);
  EXPECT_EQ(p.phi, pose.phi);
  const auto r = predictions.items().front();
  EXPECT_EQ(r.agent, pred.agent);
  EXPECT_EQ(r.step, pred.step);
  EXPECT_EQ(r.first_step, pred.first_step);
  EXPECT_EQ(r.rows, pred.rows);
  const auto c = commands.items().front();
  EXPECT_EQ(c.agent, cmd.agent);
  EXPECT_EQ(c.step, cmd.step);
  EXPECT_EQ(c.inputs, cmd.inputs);
  EXPECT_TRUE(std::signbit(c.inputs[7]));
  const auto a = actuations.items().front();
  EXPECT_EQ(a.agent, act.agent);
  EXPECT_EQ(a.step, act.step);
  EXPECT_EQ(a.fx, act.fx);
  EXPECT_EQ(a.fy, act.fy);
  EXPECT_EQ(a.torque, act.torque);
  const auto t = truths.items().front();
  EXPECT_EQ(t.agent, truth.agent);
  EXPECT_EQ(t.state, truth.state);
  EXPECT_EQ(t.input, truth.input);
  const auto s = statuses.items().front();
  EXPECT_EQ(s.process, status.process);
  EXPECT_EQ(s.step, status.step);
  EXPECT_EQ(s.state, status.state);
  EXPECT_EQ(s.deadline_misses, 1u);
  EXPECT_EQ(s.late_samples, 2u);
  EXPECT_EQ(s.dropped_samples, 3u);
  EXPECT_EQ(s.latency_s, status.latency_s);
  EXPECT_EQ(s.epoch_s, status.epoch_s);
  EXPECT_EQ(s.run, status.run);
  EXPECT_EQ(s.sent_s, status.sent_s);
  EXPECT_EQ(s.clock_readings, status.clock_readings);
  EXPECT_EQ(s.clock_offset_s, status.clock_offset_s);
  EXPECT_EQ(s.clock_offset_error_s, status.clock_offset_error_s);
}

TEST_P(BusContract, HundredAgentsShareOneKeyedTopic) {
  auto pair = make_pair(options(1));
  Inbox<bus::PoseSample> poses;
  pair.reader->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { poses.push(s); }));
  wait_matched(pair.writer, pair.reader, Topic::pose);
  for (std::uint32_t agent = 0; agent < 100; ++agent) {
    pair.writer->publish(bus::PoseSample{agent, 5, 0.01 * agent, -0.02 * agent, 0.001 * agent});
  }
  ASSERT_TRUE(poses.wait_for(100)) << "received " << poses.size() << " of 100";
  std::vector<int> seen(100, 0);
  for (const auto& p : poses.items()) {
    ASSERT_LT(p.agent, 100u);
    ++seen[p.agent];
    EXPECT_EQ(p.x, 0.01 * p.agent);
  }
  for (int n : seen) EXPECT_EQ(n, 1);
}

TEST_P(BusContract, BurstOfTenThousandArrivesInOrderWithoutLoss) {
  constexpr int kBurst = 10000;
  auto pair = make_pair(options(2, kBurst));
  Inbox<bus::PoseSample> poses;
  pair.reader->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { poses.push(s); }));
  wait_matched(pair.writer, pair.reader, Topic::pose);
  for (int k = 0; k < kBurst; ++k) {
    pair.writer->publish(bus::PoseSample{4, k, static_cast<double>(k), 0.0, 0.0});
  }
  ASSERT_TRUE(poses.wait_for(kBurst, 60s)) << "received " << poses.size() << " of " << kBurst;
  const auto items = poses.items();
  ASSERT_EQ(items.size(), static_cast<size_t>(kBurst));
  for (int k = 0; k < kBurst; ++k)
    ASSERT_EQ(items[static_cast<size_t>(k)].step, k) << "out of order at " << k;
}

// Status is volatile on every backend: what was said before a reader
// joined is not news to it.
TEST_P(BusContract, StatusReaderThatJoinsLateGetsOnlyNewSamples) {
  auto pair = make_pair(options(3));
  auto status = [](Step k) {
    return bus::StatusSample{"plant", k, bus::StatusSample::State::running, 0, 0, 0, 0.0, 0.0, {}};
  };
  for (int k = 0; k < 5; ++k) pair.writer->publish(status(k));
  Inbox<bus::StatusSample> seen;
  pair.reader->subscribe(bus::Handler<bus::StatusSample>([&](const auto& s) { seen.push(s); }));
  wait_matched(pair.writer, pair.reader, Topic::status);
  pair.writer->publish(status(100));
  ASSERT_TRUE(seen.wait_for(1));
  std::this_thread::sleep_for(100ms);  // let anything stale that would come arrive
  const auto items = seen.items();
  ASSERT_EQ(items.size(), 1u) << "a volatile reader received samples from before it joined";
  EXPECT_EQ(items.front().step, 100);
}

TEST_P(BusContract, TwoWritersForOneKeyAreBothHeard) {
  const auto o = options(4, 256);  // keep-last must hold the whole burst of one key
  auto first = make_pair(o);
  std::unique_ptr<bus::Bus> second_owner = dds() ? make_bus(GetParam(), o) : nullptr;
  bus::Bus* second = dds() ? second_owner.get() : first.writer;
  Inbox<bus::PoseSample> poses;
  first.reader->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { poses.push(s); }));
  wait_matched(first.writer, first.reader, Topic::pose, 2);
  wait_matched(second, first.reader, Topic::pose, 2);
  for (int k = 0; k < 50; ++k) {
    first.writer->publish(bus::PoseSample{9, k, 1.0, 0.0, 0.0});
    second->publish(bus::PoseSample{9, k, 2.0, 0.0, 0.0});
  }
  ASSERT_TRUE(poses.wait_for(100)) << "received " << poses.size() << " of 100";
  int from_first = 0, from_second = 0;
  Step last_first = -1, last_second = -1;
  for (const auto& p : poses.items()) {
    if (p.x == 1.0) {
      ++from_first;
      EXPECT_GT(p.step, last_first);
      last_first = p.step;
    } else {
      ++from_second;
      EXPECT_GT(p.step, last_second);
      last_second = p.step;
    }
  }
  EXPECT_EQ(from_first, 50);
  EXPECT_EQ(from_second, 50);
}

TEST_P(BusContract, OrderlyShutdownWhileSamplesFlow) {
  // Buses created and destroyed while data is in flight: no crash, no leak
  // (AddressSanitizer's leak check runs at exit), no callback after delete.
  for (int round = 0; round < 3; ++round) {
    auto pair = make_pair(options(5));
    std::atomic<int> received{0};
    pair.reader->subscribe(bus::Handler<bus::PredictionSample>([&](const auto&) { ++received; }));
    wait_matched(pair.writer, pair.reader, Topic::prediction);
    for (int k = 0; k < 200; ++k) pair.writer->publish(prediction(1, k));
  }
  SUCCEED();
}

INSTANTIATE_TEST_SUITE_P(Backends, BusContract, ::testing::ValuesIn(available_vendors()),
                         [](const auto& vendor) { return vendor.param; });

// What only a network backend does: validate at the boundary and keep a
// bounded history per key.
class DdsContract : public BusContract {};

std::vector<std::string> dds_vendors() {
  std::vector<std::string> v;
  for (const auto& name : available_vendors()) {
    if (name != "inprocess") v.push_back(name);
  }
  return v;
}

TEST_P(DdsContract, MalformedSamplesAreDroppedAndCounted) {
  auto o = options(6);
  o.limits.agent_count = 10;
  o.limits.max_rows = 30;
  auto pair = make_pair(o);
  auto* reader = dynamic_cast<DdsBus*>(pair.reader);
  Inbox<bus::PoseSample> poses;
  Inbox<bus::PredictionSample> predictions;
  pair.reader->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { poses.push(s); }));
  pair.reader->subscribe(
      bus::Handler<bus::PredictionSample>([&](const auto& s) { predictions.push(s); }));
  wait_matched(pair.writer, pair.reader, Topic::pose);
  wait_matched(pair.writer, pair.reader, Topic::prediction);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  pair.writer->publish(bus::PoseSample{1, 10, nan, 0.0, 0.0});  // non-finite
  pair.writer->publish(bus::PoseSample{1, 11, 0.0, std::numeric_limits<double>::infinity(), 0.0});
  pair.writer->publish(bus::PoseSample{42, 12, 0.0, 0.0, 0.0});              // unknown agent
  pair.writer->publish(bus::PoseSample{1, 13, 0.5, 0.0, 0.0});               // good
  pair.writer->publish(bus::PoseSample{1, 13 + 10'000'000, 0.0, 0.0, 0.0});  // far future
  pair.writer->publish(bus::PredictionSample{1, 14, 15, {1.0, 2.0}});        // not triples
  pair.writer->publish(bus::PredictionSample{1, 15, 16, std::vector<double>(33, 0.0)});  // too long
  pair.writer->publish(bus::PredictionSample{1, 16, 17, {1.0, nan, 3.0}});  // non-finite
  pair.writer->publish(bus::PredictionSample{1, 17, 18, {1.0, 2.0, 3.0}});  // good
  pair.writer->publish(bus::PoseSample{1, 18, 0.75, 0.0, 0.0});             // good, the marker
  ASSERT_TRUE(poses.wait_for(2));
  ASSERT_TRUE(predictions.wait_for(1));
  // Both good poses arrived and nothing else: the marker came after every bad one.
  for (int i = 0; i < 100 && reader->drops().total() < 7; ++i) std::this_thread::sleep_for(10ms);
  const auto got = poses.items();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].x, 0.5);
  EXPECT_EQ(got[1].x, 0.75);
  EXPECT_EQ(predictions.items().size(), 1u);
  EXPECT_EQ(reader->drops().get(Topic::pose, DropReason::non_finite), 2u);
  EXPECT_EQ(reader->drops().get(Topic::pose, DropReason::unknown_agent), 1u);
  EXPECT_EQ(reader->drops().get(Topic::pose, DropReason::step_out_of_window), 1u);
  EXPECT_EQ(reader->drops().get(Topic::prediction, DropReason::bad_length), 2u);
  EXPECT_EQ(reader->drops().get(Topic::prediction, DropReason::non_finite), 1u);
  EXPECT_EQ(reader->drops().total(), 7u);
}

// The clock fields of a status (runtime/clock_offset.hpp) are checked like
// any other: a forged or broken one must not reach the offset estimate.
TEST_P(DdsContract, MalformedClockFieldsOfAStatusAreDroppedAndCounted) {
  auto pair = make_pair(options(13));
  auto* reader = dynamic_cast<DdsBus*>(pair.reader);
  Inbox<bus::StatusSample> statuses;
  pair.reader->subscribe(bus::Handler<bus::StatusSample>([&](const auto& s) { statuses.push(s); }));
  wait_matched(pair.writer, pair.reader, Topic::status);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto status = [](double sent, std::vector<bus::ClockReading> readings) {
    bus::StatusSample s{"plant", 1, bus::StatusSample::State::running, 0, 0, 0, 0.0, 0.0, {}};
    s.sent_s = sent;
    s.clock_readings = std::move(readings);
    return s;
  };
  pair.writer->publish(status(nan, {}));                   // non-finite
  pair.writer->publish(status(1.0, {{"recorder", nan}}));  // non-finite
  pair.writer->publish(status(1.0, {{"", 0.001}}));        // bad length
  auto infinite_offset = status(1.0, {});
  infinite_offset.clock_offset_error_s = std::numeric_limits<double>::infinity();
  pair.writer->publish(infinite_offset);                     // non-finite
  pair.writer->publish(status(2.0, {{"recorder", 0.002}}));  // good
  ASSERT_TRUE(statuses.wait_for(1));
  for (int i = 0; i < 100 && reader->drops().total() < 4; ++i) std::this_thread::sleep_for(10ms);
  const auto got = statuses.items();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].sent_s, 2.0);
  EXPECT_EQ(reader->drops().get(Topic::status, DropReason::non_finite), 3u);
  EXPECT_EQ(reader->drops().get(Topic::status, DropReason::bad_length), 1u);
}

TEST_P(DdsContract, HistoryDepthBoundsWhatASlowReaderGets) {
  constexpr int kDepth = 4;
  auto o = options(7, kDepth);
  o.delivery = Delivery::waitset;  // a listener would hold up reception instead
  auto pair = make_pair(o);
  std::mutex gate;
  std::unique_lock<std::mutex> hold(gate);  // the handler blocks on its first sample
  Inbox<bus::PoseSample> poses;
  pair.reader->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) {
    if (s.step == 0) std::lock_guard<std::mutex> wait(gate);
    poses.push(s);
  }));
  wait_matched(pair.writer, pair.reader, Topic::pose);
  pair.writer->publish(bus::PoseSample{2, 0, 0.0, 0.0, 0.0});
  std::this_thread::sleep_for(200ms);  // the reader is now blocked in its handler
  for (int k = 1; k <= 200; ++k) pair.writer->publish(bus::PoseSample{2, k, 0.0, 0.0, 0.0});
  std::this_thread::sleep_for(300ms);
  hold.unlock();
  ASSERT_TRUE(poses.wait_for(2));
  // Wait until the newest sample has arrived, then count.
  for (int i = 0; i < 500 && poses.items().back().step != 200; ++i)
    std::this_thread::sleep_for(10ms);
  const auto items = poses.items();
  EXPECT_EQ(items.back().step, 200) << "the newest sample must survive";
  // The first, then at most the reader's history depth (plus what was in the
  // middle of delivery when the handler blocked).
  EXPECT_LE(items.size(), static_cast<size_t>(1 + kDepth + 2))
      << "keep-last depth " << kDepth << " not honoured";
  for (size_t i = 1; i < items.size(); ++i) EXPECT_GT(items[i].step, items[i - 1].step);
}

// Cyclone runs a same-process reader's listener inside dds_write: the bus
// must still call handlers off the publisher's thread, and a handler that
// publishes (an echo, as a controller answering a pose does) must neither
// recurse nor deadlock. Both delivery modes.
TEST_P(DdsContract, HandlersRunOffThePublishersThreadAndMayPublish) {
  constexpr int kCount = 200;
  for (const Delivery mode : {Delivery::listener, Delivery::waitset}) {
    auto o = options(8, kCount);  // deep enough that the burst overwrites nothing
    o.delivery = mode;
    auto pair = make_pair(o);
    const auto publisher = std::this_thread::get_id();
    std::atomic<int> on_publisher{0};
    pair.reader->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) {
      if (std::this_thread::get_id() == publisher) ++on_publisher;
      pair.reader->publish(bus::ActuationSample{s.agent, s.step, s.x, 0.0, 0.0});
    }));
    Inbox<bus::ActuationSample> echoes;
    pair.writer->subscribe(bus::Handler<bus::ActuationSample>([&](const auto& s) {
      if (std::this_thread::get_id() == publisher) ++on_publisher;
      echoes.push(s);
    }));
    wait_matched(pair.writer, pair.reader, Topic::pose);
    wait_matched(pair.reader, pair.writer, Topic::actuation);
    for (int k = 0; k < kCount; ++k)
      pair.writer->publish(bus::PoseSample{3, k, 0.25 * k, 0.0, 0.0});
    ASSERT_TRUE(echoes.wait_for(kCount))
        << GetParam() << ": " << echoes.size() << " of " << kCount << " echoes arrived, mode "
        << (mode == Delivery::listener ? "listener" : "waitset") << ", last step "
        << (echoes.size() > 0 ? echoes.items().back().step : -1);
    const auto got = echoes.items();
    for (int k = 0; k < kCount; ++k) {
      EXPECT_EQ(got[static_cast<std::size_t>(k)].step, k);
      EXPECT_EQ(got[static_cast<std::size_t>(k)].fx, 0.25 * k);
    }
    EXPECT_EQ(on_publisher.load(), 0) << "a handler ran on the publisher's thread";
  }
}

// The sample topics are transient-local (docs/transport.md#durability): a
// reader that joins late first gets what is still in the writer's keep-last
// history, per agent, in order, then the new samples.
TEST_P(DdsContract, LateReaderOfASampleTopicGetsTheWritersHistory) {
  constexpr int kDepth = 4;
  auto pair = make_pair(options(11, kDepth));
  for (Step k = 0; k < 10; ++k) pair.writer->publish(bus::PoseSample{1, k, 1.0, 2.0, 3.0});
  Inbox<bus::PoseSample> poses;
  pair.reader->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { poses.push(s); }));
  wait_matched(pair.writer, pair.reader, Topic::pose);
  ASSERT_TRUE(poses.wait_for(kDepth));  // the history comes with the match
  pair.writer->publish(bus::PoseSample{1, 100, 1.0, 2.0, 3.0});
  ASSERT_TRUE(poses.wait_for(kDepth + 1));
  std::this_thread::sleep_for(100ms);  // room for anything that should not come
  std::vector<Step> steps;
  for (const auto& p : poses.items()) steps.push_back(p.step);
  EXPECT_EQ(steps, (std::vector<Step>{6, 7, 8, 9, 100}));
}

// Routed topics (DdsOptions::routes): a sample about agent i goes through the
// writer of i's partition and reaches only readers of that partition; one
// whose partition the bus has no writer in is counted, not sent.
TEST_P(DdsContract, RoutedSamplesReachOnlyReadersOfTheirPartition) {
  const std::vector<std::string> of_agent{"smcpc/test/a", "smcpc/test/b", "smcpc/test/b"};
  auto routed = [&](std::vector<std::string> writes, std::vector<std::string> reads) {
    auto o = options(9);
    o.routes[static_cast<std::size_t>(Topic::pose)] = {of_agent, std::move(writes),
                                                       std::move(reads)};
    return make_bus(GetParam(), o);
  };
  auto writer = routed({"smcpc/test/a", "smcpc/test/b"}, {});
  auto reader_a = routed({}, {"smcpc/test/a"});
  auto reader_b = routed({}, {"smcpc/test/b"});
  Inbox<bus::PoseSample> got_a, got_b;
  reader_a->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { got_a.push(s); }));
  reader_b->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { got_b.push(s); }));
  auto* w = dynamic_cast<DdsBus*>(writer.get());
  auto* ra = dynamic_cast<DdsBus*>(reader_a.get());
  auto* rb = dynamic_cast<DdsBus*>(reader_b.get());
  ASSERT_TRUE(w->wait_for_readers(Topic::pose, 2, kMatchTimeout));  // one per partition
  ASSERT_TRUE(ra->wait_for_writers(Topic::pose, 1, kMatchTimeout));
  ASSERT_TRUE(rb->wait_for_writers(Topic::pose, 1, kMatchTimeout));
  for (Step k = 0; k < 5; ++k) {
    for (std::uint32_t agent = 0; agent < 3; ++agent) {
      writer->publish(bus::PoseSample{agent, k, 0.1 * agent, 0.0, 0.0});
    }
  }
  // A reader without a writer: nothing to send its pose through.
  reader_b->publish(bus::PoseSample{1, 9, 0.0, 0.0, 0.0});
  EXPECT_EQ(rb->unrouted(), 1u);
  ASSERT_TRUE(got_a.wait_for(5));
  ASSERT_TRUE(got_b.wait_for(10));
  std::this_thread::sleep_for(300ms);  // room for anything that should not come
  EXPECT_EQ(w->matched_readers(Topic::pose), 2);
  EXPECT_EQ(rb->matched_readers(Topic::pose), 0);  // it has no pose writer
  const auto a = got_a.items();
  const auto b = got_b.items();
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), 10u);
  for (const auto& s : a) EXPECT_EQ(s.agent, 0u);
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(b[i].agent, 1u + i % 2);  // in write order, agent 1 then 2 each step
    EXPECT_EQ(b[i].step, static_cast<Step>(i / 2));
  }
}

// DdsOptions::run: buses of one run hear each other and nothing of another
// run on the same domain, on routed and unrouted topics; a watcher hears
// every run's status and sends nothing any run reads.
TEST_P(DdsContract, TwoRunsOnOneDomainNeverMix) {
  const std::vector<std::string> of_agent{"smcpc/cloud/a"};
  auto in_run = [&](const std::string& run, bool watch = false) {
    auto o = options(10);
    o.run = run;
    o.watch_every_run = watch;
    if (!watch) o.routes[static_cast<std::size_t>(Topic::pose)] = {of_agent, of_agent, of_agent};
    return make_bus(GetParam(), o);
  };
  auto a1 = in_run("run-a");
  auto a2 = in_run("run-a");
  auto b = in_run("run-b");
  auto watcher = in_run("", true);
  Inbox<bus::PoseSample> poses_a, poses_b;
  Inbox<bus::CommandSample> commands_a, commands_b;
  Inbox<bus::StatusSample> seen;
  a2->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { poses_a.push(s); }));
  a2->subscribe(bus::Handler<bus::CommandSample>([&](const auto& s) { commands_a.push(s); }));
  b->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { poses_b.push(s); }));
  b->subscribe(bus::Handler<bus::CommandSample>([&](const auto& s) { commands_b.push(s); }));
  watcher->subscribe(bus::Handler<bus::StatusSample>([&](const auto& s) { seen.push(s); }));
  auto* w = dynamic_cast<DdsBus*>(a1.get());
  ASSERT_TRUE(w->wait_for_readers(Topic::pose, 1, kMatchTimeout));
  ASSERT_TRUE(w->wait_for_readers(Topic::command, 1, kMatchTimeout));
  // Status is volatile: both runs' status writers and the watcher's reader
  // must know each other before anything is said.
  ASSERT_TRUE(w->wait_for_readers(Topic::status, 1, kMatchTimeout));  // the watcher
  ASSERT_TRUE(dynamic_cast<DdsBus*>(b.get())->wait_for_readers(Topic::status, 1, kMatchTimeout));
  ASSERT_TRUE(
      dynamic_cast<DdsBus*>(watcher.get())->wait_for_writers(Topic::status, 3, kMatchTimeout));
  ASSERT_TRUE(dynamic_cast<DdsBus*>(a2.get())->wait_for_writers(Topic::command, 2, kMatchTimeout));
  ASSERT_TRUE(dynamic_cast<DdsBus*>(b.get())->wait_for_writers(Topic::command, 1, kMatchTimeout));
  for (Step k = 0; k < 3; ++k) {
    a1->publish(bus::PoseSample{0, k, 1.0, 0.0, 0.0});
    a1->publish(bus::CommandSample{0, k, {1.0, 2.0, 3.0}});
    b->publish(bus::PoseSample{0, 100 + k, 2.0, 0.0, 0.0});
  }
  a1->publish(
      bus::StatusSample{"plant", 3, bus::StatusSample::State::running, 0, 0, 0, 0.0, 0.0, "run-a"});
  b->publish(
      bus::StatusSample{"plant", 5, bus::StatusSample::State::running, 0, 0, 0, 0.0, 0.0, "run-b"});
  ASSERT_TRUE(poses_a.wait_for(3));
  ASSERT_TRUE(commands_a.wait_for(3));
  ASSERT_TRUE(seen.wait_for(2));
  std::this_thread::sleep_for(300ms);  // room for anything that should not come
  for (const auto& p : poses_a.items()) EXPECT_EQ(p.x, 1.0);  // none of run b's
  EXPECT_EQ(poses_a.size(), 3u);
  for (const auto& p : poses_b.items()) EXPECT_EQ(p.x, 2.0);  // its own only
  EXPECT_EQ(commands_b.size(), 0u);
  std::set<std::string> runs;
  for (const auto& s : seen.items()) runs.insert(s.run);
  EXPECT_EQ(runs, (std::set<std::string>{"run-a", "run-b"}));
  // The watcher's writers are in no run's partition.
  EXPECT_EQ(dynamic_cast<DdsBus*>(watcher.get())->matched_readers(Topic::command), 0);
  EXPECT_EQ(w->matched_readers(Topic::command), 1);  // a2 only
}

// transport.network: lan with peers, on loopback (the one interface every
// test host has): the vendor loads the profile made for it and two
// participants find each other by unicast.
TEST_P(DdsContract, LanWithPeersDiscoversByUnicastOnly) {
  auto o = options(12);
  o.lan = LanOptions{"lo", "127.0.0.1", {"127.0.0.1"}};
  auto pair = make_pair(o);
  Inbox<bus::PoseSample> poses;
  pair.reader->subscribe(bus::Handler<bus::PoseSample>([&](const auto& s) { poses.push(s); }));
  wait_matched(pair.writer, pair.reader, Topic::pose);
  pair.writer->publish(bus::PoseSample{1, 7, 1.0, 2.0, 3.0});
  ASSERT_TRUE(poses.wait_for(1));
  EXPECT_EQ(poses.items().front().step, 7);
}

INSTANTIATE_TEST_SUITE_P(Backends, DdsContract, ::testing::ValuesIn(dds_vendors()),
                         [](const auto& vendor) { return vendor.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(DdsContract);

TEST(VendorSelection, UnknownVendorListsWhatThisBuildHas) {
  try {
    make_bus("opensplice", DdsOptions{});
    FAIL() << "expected UnknownVendor";
  } catch (const UnknownVendor& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'opensplice'"), std::string::npos) << what;
    for (const auto& v : available_vendors()) EXPECT_NE(what.find(v), std::string::npos) << what;
  }
}

TEST(VendorSelection, EnvironmentOverridesTheConfiguration) {
  ::setenv("SMCPC_DDS_VENDOR", "cyclonedds", 1);
  EXPECT_EQ(resolve_vendor("fastdds"), "cyclonedds");
  ::setenv("SMCPC_DDS_VENDOR", "", 1);
  EXPECT_EQ(resolve_vendor("fastdds"), "fastdds");
  ::unsetenv("SMCPC_DDS_VENDOR");
  EXPECT_EQ(resolve_vendor("inprocess"), "inprocess");
}

TEST(VendorSelection, DomainIdIsValidated) {
  for (const auto& v : dds_vendors()) {
    DdsOptions o;
    o.domain_id = 233;
    EXPECT_THROW(make_bus(v, o), std::invalid_argument) << v;
  }
}

TEST(ScenarioOptions, QosAndLimitsComeFromTheScenario) {
  const auto sc = config::load_scenario_from_string(R"(
timing: {duration: 1}
transport:
  vendor: fastdds
  domain_id: 17
  qos: {depth: 8, heartbeat: 0.02, topics: {pose: {depth: 32}, status: {reliable: false}}}
clouds: [{name: c, intra_delay: 1, agents: [a, b]}]
controller: {horizon: {Nu: 4, Ny: 6}}
agents:
  - {name: a, mass: 1, inertia: 1, sensor_delay: 1, actuator_delay: 2, neighbors: [b]}
  - {name: b, mass: 1, inertia: 1, sensor_delay: 1, actuator_delay: 1, neighbors: [a]}
)",
                                                    "qos.yaml");
  const DdsOptions o = service::dds_options(sc);
  EXPECT_EQ(o.domain_id, 17);
  EXPECT_EQ(o.qos[Topic::pose].depth, 32);
  EXPECT_EQ(o.qos[Topic::prediction].depth, 8);
  EXPECT_TRUE(o.qos[Topic::pose].reliable);
  EXPECT_FALSE(o.qos[Topic::status].reliable);
  EXPECT_GT(o.qos[Topic::status].deadline_s, 0.0);  // the defaults under the overrides
  EXPECT_EQ(o.qos.heartbeat_s, 0.02);
  EXPECT_EQ(o.limits.agent_count, 2u);
  EXPECT_EQ(o.limits.max_inputs, 15u);
  EXPECT_GE(o.limits.max_rows, 3u * (6 + 1 + 2));  // N_y + cbar for these delays
}

}  // namespace
}  // namespace smcpc::transport
