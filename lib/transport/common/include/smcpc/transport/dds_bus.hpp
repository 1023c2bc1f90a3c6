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
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "smcpc/bus/bus.hpp"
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
using Routes = std::array<TopicRoute, bus::kTopicCount>;

/// transport.network: lan, resolved on this host (services/common/lan.hpp).
struct LanOptions {
  std::string interface;           ///< its name, e.g. "eth0"
  std::string address;             ///< its IPv4 address: DDS sends and listens only there
  std::vector<std::string> peers;  ///< unicast discovery to these; empty: multicast
};

/// DDS Security (the builtin PKI-DH, Access-Permissions and AES-GCM-GMAC
/// plugins of both vendors): absolute paths of the files `smcpc security
/// init` makes for one process (docs/security.md).
struct SecurityFiles {
  std::string identity_ca;
  std::string identity_certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
};

/// Every topic: what a bus writes unless told otherwise.
constexpr std::array<bool, bus::kTopicCount> every_topic() {
  std::array<bool, bus::kTopicCount> all{};
  all.fill(true);
  return all;
}

struct DdsOptions {
  Delivery delivery = Delivery::listener;
  int domain_id = 0;  ///< 0..232
  QosPolicy qos = QosPolicy::defaults();
  SampleLimits limits;
  /// Confine discovery and traffic to loopback with the shipped config/dds
  /// files, unless the user set CYCLONEDDS_URI / FASTRTPS_DEFAULT_PROFILES_FILE.
  bool loopback_only = true;
  /// With loopback_only: set, the one LAN interface instead of loopback,
  /// with a profile made from it (network_profiles.hpp).
  std::optional<LanOptions> lan;
  /// Per topic; all unrouted by default.
  Routes routes{};
  /// The run this bus belongs to (transport.run_id). Non-empty: every
  /// writer and reader is in the run's partitions (run_partition()), so two
  /// runs on one domain never match; empty: the default partition, as one
  /// run alone on its domain.
  std::string run;
  /// A bus that only watches (smcpc launch looking for other runs): its
  /// readers read every run's partitions, its writers are in none of them.
  bool watch_every_run = false;
  /// The topics this bus has writers of (index: Topic); a topic not written
  /// has no writer (nor, until something subscribes, a DDS topic), and a
  /// sample published on it is not sent but counted as unrouted(). Under
  /// DDS Security a process may create only the writers its permissions
  /// grant.
  std::array<bool, bus::kTopicCount> writes = every_topic();
  /// Set: the participant authenticates with these files and every topic is
  /// protected as their governance says; unset: plain DDS.
  std::optional<SecurityFiles> security;
  /// The DDS topic name of each topic; an empty entry: topic_name(). A
  /// secure run names its topics (and partitions) opaquely, since the
  /// permissions that name them travel in clear (docs/security.md).
  std::array<std::string, bus::kTopicCount> topic_names{};
};

/// The DDS partition of `partition` (a route's, or "" for an unrouted topic)
/// in run `run`: "smcpc/run/<run>" or "smcpc/run/<run>/<partition>"; with an
/// empty run, `partition` itself.
std::string run_partition(const std::string& run, const std::string& partition);

namespace detail {
// One write(const T&, writer) hook per sample type, for the backends.
template <typename T>
class WriteHook {
 protected:
  WriteHook() = default;
  ~WriteHook() = default;
  WriteHook(const WriteHook&) = default;
  WriteHook& operator=(const WriteHook&) = default;
  virtual void write(const T& sample, std::size_t writer) = 0;
};
template <typename... Ts>
class WriteHooks : protected WriteHook<Ts>... {
 protected:
  WriteHooks() = default;
  ~WriteHooks() = default;
  WriteHooks(const WriteHooks&) = default;
  WriteHooks& operator=(const WriteHooks&) = default;
  using WriteHook<Ts>::write...;
};
}  // namespace detail

class DdsBus : public bus::Implements<DdsBus>, protected bus::ForEachSample<detail::WriteHooks> {
 public:
  DdsBus(std::string vendor, DdsOptions options);
  ~DdsBus() override;

  /// The contract's publish(): through the writer of the sample's agent's
  /// partition (routed topics), else the topic's one writer.
  template <typename T>
  void publish_sample(const T& s) {
    if (!options_.writes[bus::index(T::kTopic)]) return note_unwritten(T::kTopic);
    if constexpr (bus::AgentSample<T>) {
      const auto& slots = writer_of_agent_[bus::index(T::kTopic)];
      if (!slots.empty()) {
        if (s.agent < slots.size() && slots[s.agent] >= 0) {
          return write(s, static_cast<std::size_t>(slots[s.agent]));
        }
        return note_unrouted(T::kTopic, s.agent);
      }
    }
    write(s, 0);
  }
  /// The contract's subscribe(); the topic's reader is created at the first.
  template <typename T>
  void subscribe_sample(bus::Handler<T> h);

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
  [[nodiscard]] virtual bool flush(std::chrono::milliseconds timeout) = 0;
  /// Under DDS Security: remote participants that failed authentication or
  /// access control (a wrong CA, forged permissions) since this bus began,
  /// each retry counted (Fast DDS: its listener; Cyclone DDS 0.10, which has
  /// no API for it: the failures its handshakes log, per process and
  /// domain); std::nullopt when security is off.
  virtual std::optional<std::uint64_t> rejected_participants() const { return std::nullopt; }
  /// Under DDS Security: remote participants discovered at least `age` ago
  /// whose authentication handshake has neither succeeded nor failed. Fast
  /// DDS 2.9 leaves a pair that way for good now and then (docs/security.md,
  /// Fast DDS); other vendors and plain runs: always 0.
  virtual int stalled_handshakes(std::chrono::nanoseconds /*age*/) const { return 0; }
  /// Replaces this bus's participant with a new one (a new GUID, so that
  /// every peer starts a new handshake with it), with the same writers and
  /// readers; the handlers stay. The new writers start with empty histories
  /// and samples not yet delivered are lost, so a process calls it only
  /// before its first step. Returns false (and does
  /// nothing) where the vendor needs no such thing.
  virtual bool renew_participant() { return false; }
  /// Polls until matched_readers(topic) >= n or the timeout; true if reached.
  [[nodiscard]] bool wait_for_readers(Topic topic, int n, std::chrono::milliseconds timeout) const;
  [[nodiscard]] bool wait_for_writers(Topic topic, int n, std::chrono::milliseconds timeout) const;

  /// The name of `topic` on the wire: DdsOptions::topic_names, else topic_name().
  std::string_view dds_topic_name(Topic topic) const;

  const std::string& vendor() const { return vendor_; }
  const DdsOptions& options() const { return options_; }
  const DropCounters& drops() const { return drops_; }
  /// Samples that publish() could not send: of a topic this bus does not
  /// write (DdsOptions::writes), or routed, but about an agent whose
  /// partition this bus has no writer in (or beyond the routes).
  std::uint64_t unrouted() const { return unrouted_.total(); }

  /// The partitions this bus has a writer in for `topic`, in writer order:
  /// none when `writes[topic]` is false, `routes[topic].writes` when routed,
  /// else the one default partition (""), each as run_partition() names it.
  std::vector<std::string> writer_partitions(Topic topic) const;
  /// The partitions the reader of `topic` reads: `routes[topic].reads`
  /// when routed, else {""}, each as run_partition() names it; {""} means
  /// the participant's default subscriber. Empty (routed, nothing to read):
  /// the bus creates no reader, and subscribing delivers nothing.
  std::vector<std::string> reader_partitions(Topic topic) const;

 protected:
  // A backend implements, per sample type,
  //   void write(const T& s, std::size_t writer) override;
  // (writer: an index into writer_partitions(T::kTopic)), usually through
  // ImplementWrites below.
  using bus::ForEachSample<detail::WriteHooks>::write;
  /// Creates the reader of `topic`; called once, at its first subscription.
  virtual void open_reader(Topic topic) = 0;

  /// Called by the backend's delivery thread with a converted sample:
  /// validated (dropped and counted if malformed), then handed to the
  /// handlers of its topic.
  template <typename T>
  void deliver(const T& sample);

 private:
  template <typename T>
  struct Slot {
    std::mutex mutex;
    std::vector<bus::Handler<T>> handlers;
    StepWindow window;
  };
  void note_unrouted(Topic topic, std::uint32_t agent);
  void note_unwritten(Topic topic);

  std::string vendor_;
  DdsOptions options_;
  DropCounters drops_;
  // Per routed topic, agent -> index into routes.writes (-1: none); empty
  // for an unrouted topic.
  std::array<std::vector<int>, bus::kTopicCount> writer_of_agent_;
  RateLimiter unrouted_;
  bus::PerSampleTuple<Slot> slots_;
};

/// Implements every write hook of DdsBus by calling the backend's
///   template <typename T> void write_sample(const T& sample, std::size_t writer);
/// class MyBackend final : public ImplementWrites<MyBackend> { ... };
template <typename Impl, typename List = bus::Samples>
class ImplementWrites;
template <typename Impl>
class ImplementWrites<Impl, bus::TypeList<>> : public DdsBus {
 public:
  using DdsBus::DdsBus;

 protected:
  using DdsBus::write;
};
template <typename Impl, typename T, typename... Rest>
class ImplementWrites<Impl, bus::TypeList<T, Rest...>>
    : public ImplementWrites<Impl, bus::TypeList<Rest...>> {
  using Next = ImplementWrites<Impl, bus::TypeList<Rest...>>;

 public:
  using Next::Next;

 protected:
  using Next::write;
  void write(const T& sample, std::size_t writer) override {
    static_cast<Impl*>(this)->write_sample(sample, writer);
  }
};

template <typename T>
void DdsBus::subscribe_sample(bus::Handler<T> h) {
  auto& slot = std::get<Slot<T>>(slots_);
  bool first = false;
  {
    const std::lock_guard<std::mutex> lock(slot.mutex);
    first = slot.handlers.empty();
    slot.handlers.push_back(std::move(h));
  }
  if (!first) return;
  try {
    open_reader(T::kTopic);
  } catch (...) {
    // No reader: forget the handler, so that a later subscribe tries again.
    const std::lock_guard<std::mutex> lock(slot.mutex);
    slot.handlers.clear();
    throw;
  }
}

template <typename T>
void DdsBus::deliver(const T& sample) {
  std::uint32_t agent = 0;
  if constexpr (bus::AgentSample<T>) agent = sample.agent;
  if (const auto reason = check(sample, options_.limits)) {
    drops_.count(T::kTopic, *reason, agent, sample.step);
    return;
  }
  auto& slot = std::get<Slot<T>>(slots_);
  if (!slot.window.accept(sample.step, options_.limits.step_window)) {
    drops_.count(T::kTopic, DropReason::step_out_of_window, agent, sample.step);
    return;
  }
  const std::lock_guard<std::mutex> lock(slot.mutex);
  for (const auto& h : slot.handlers) h(sample);
}

}  // namespace smcpc::transport
