#pragma once
// What every DDS backend shares, above the vendor: the handler registry, the
// validation of incoming samples (dropped and counted, never delivered), and
// the options. A backend only creates its entities, translates samples
// between these domain types and its generated wire types, and calls
// deliver() from its delivery thread.

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "smcpc/runtime/bus.hpp"
#include "smcpc/transport/rate_limiter.hpp"
#include "smcpc/transport/sample_checks.hpp"
#include "smcpc/transport/topics.hpp"

namespace smcpc::transport {

/// How a backend hands samples to the handlers.
enum class Delivery {
  /// On the middleware's receive thread, as soon as a sample arrives: the
  /// lowest latency, but a slow handler holds up that reader's reception.
  listener,
  /// On the bus's own delivery thread: samples wait in the reader's history
  /// (keep-last depth) while a handler runs, so a slow handler loses the
  /// oldest samples of a key instead of stalling the middleware.
  waitset,
};

/// Where the samples of one topic go, by DDS partition. Unrouted (the
/// default): one writer and one reader in the default partition, and every
/// reader of the topic gets every sample. Routed: a sample about agent i is
/// written into partition `partition_of_agent[i]` through this bus's writer
/// in that partition, and this bus's reader reads only the partitions in
/// `reads`. Partitions are matched at discovery, so a sample is never sent
/// to a process that does not read its partition. The status topic is never
/// routed (its samples name a process, not an agent).
struct TopicRoute {
  std::vector<std::string> partition_of_agent;  ///< empty: not routed
  std::vector<std::string> writes;              ///< partitions this bus writes into, a writer each
  std::vector<std::string> reads;               ///< partitions its reader reads
  bool routed() const { return !partition_of_agent.empty(); }
};
using Routes = std::array<TopicRoute, kAllTopics.size()>;

struct DdsOptions {
  Delivery delivery = Delivery::listener;
  int domain_id = 0;  ///< 0..232
  QosPolicy qos = QosPolicy::defaults();
  SampleLimits limits;
  /// Confine discovery and traffic to loopback with the shipped config/dds
  /// files, unless the user set CYCLONEDDS_URI / FASTRTPS_DEFAULT_PROFILES_FILE.
  bool loopback_only = true;
  /// Per topic; all unrouted by default.
  Routes routes{};
};

class DdsBus : public runtime::Bus {
 public:
  DdsBus(std::string vendor, DdsOptions options);
  ~DdsBus() override;

  void publish(const runtime::PoseSample& s) override { route(Topic::pose, s); }
  void publish(const runtime::PredictionSample& s) override { route(Topic::prediction, s); }
  void publish(const runtime::CommandSample& s) override { route(Topic::command, s); }
  void publish(const runtime::ActuationSample& s) override { route(Topic::actuation, s); }
  void publish(const runtime::TruthSample& s) override { route(Topic::truth, s); }
  void publish(const runtime::StatusSample& s) override { write(s, 0); }

  void subscribe(runtime::Handler<runtime::PoseSample> h) override;
  void subscribe(runtime::Handler<runtime::PredictionSample> h) override;
  void subscribe(runtime::Handler<runtime::CommandSample> h) override;
  void subscribe(runtime::Handler<runtime::ActuationSample> h) override;
  void subscribe(runtime::Handler<runtime::TruthSample> h) override;
  void subscribe(runtime::Handler<runtime::StatusSample> h) override;

  /// Readers matched by this bus's writers of `topic` (summed over its
  /// partitions when routed), its own reader included.
  virtual int matched_readers(Topic topic) const = 0;
  /// Writers matched by this bus's reader of `topic` (0 if it has none),
  /// including this bus's own writer of that topic.
  virtual int matched_writers(Topic topic) const = 0;
  /// Blocks until every sample written so far is acknowledged by every
  /// matched reliable reader, or the timeout; true if all were. A process
  /// calls it before it leaves, so that its last samples are not lost with
  /// its participant.
  virtual bool flush(std::chrono::milliseconds timeout) = 0;
  /// Polls until matched_readers(topic) >= n or the timeout; true if reached.
  bool wait_for_readers(Topic topic, int n, std::chrono::milliseconds timeout) const;
  bool wait_for_writers(Topic topic, int n, std::chrono::milliseconds timeout) const;

  const std::string& vendor() const { return vendor_; }
  const DdsOptions& options() const { return options_; }
  const DropCounters& drops() const { return drops_; }
  /// Samples that publish() could not send: routed, but about an agent
  /// whose partition this bus has no writer in (or beyond the routes).
  std::uint64_t unrouted() const { return unrouted_.total(); }

  /// The partitions this bus has a writer in for `topic`, in writer order:
  /// `routes[topic].writes` when routed, else the one default partition ("").
  std::vector<std::string> writer_partitions(Topic topic) const;

 protected:
  // Writes through this bus's writer number `writer` of the sample's topic
  // (an index into writer_partitions()).
  virtual void write(const runtime::PoseSample& s, std::size_t writer) = 0;
  virtual void write(const runtime::PredictionSample& s, std::size_t writer) = 0;
  virtual void write(const runtime::CommandSample& s, std::size_t writer) = 0;
  virtual void write(const runtime::ActuationSample& s, std::size_t writer) = 0;
  virtual void write(const runtime::TruthSample& s, std::size_t writer) = 0;
  virtual void write(const runtime::StatusSample& s, std::size_t writer) = 0;
  /// Creates the reader of `topic`; called once, at its first subscription.
  virtual void open_reader(Topic topic) = 0;

  // Called by the backend's delivery thread with a converted sample.
  void deliver(const runtime::PoseSample& s);
  void deliver(const runtime::PredictionSample& s);
  void deliver(const runtime::CommandSample& s);
  void deliver(const runtime::ActuationSample& s);
  void deliver(const runtime::TruthSample& s);
  void deliver(const runtime::StatusSample& s);

 private:
  template <typename T>
  struct Slot {
    std::mutex mutex;
    std::vector<runtime::Handler<T>> handlers;
    StepWindow window;
  };
  // The writer of the sample's agent, or counted as unrouted.
  template <typename T>
  void route(Topic topic, const T& s) {
    const auto& slots = writer_of_agent_[static_cast<std::size_t>(topic)];
    if (slots.empty()) return write(s, 0);
    if (s.agent < slots.size() && slots[s.agent] >= 0) {
      return write(s, static_cast<std::size_t>(slots[s.agent]));
    }
    note_unrouted(topic, s.agent);
  }
  void note_unrouted(Topic topic, std::uint32_t agent);
  template <typename T>
  void add(Topic topic, Slot<T>& slot, runtime::Handler<T> h);
  template <typename T>
  void dispatch(Topic topic, Slot<T>& slot, const T& sample, std::uint32_t agent);

  std::string vendor_;
  DdsOptions options_;
  DropCounters drops_;
  // Per routed topic, agent -> index into routes.writes (-1: none); empty
  // for an unrouted topic.
  std::array<std::vector<int>, kAllTopics.size()> writer_of_agent_;
  RateLimiter unrouted_;
  Slot<runtime::PoseSample> pose_;
  Slot<runtime::PredictionSample> prediction_;
  Slot<runtime::CommandSample> command_;
  Slot<runtime::ActuationSample> actuation_;
  Slot<runtime::TruthSample> truth_;
  Slot<runtime::StatusSample> status_;
};

}  // namespace smcpc::transport
