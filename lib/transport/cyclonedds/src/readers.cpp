// CycloneDdsBus: readers and the delivery thread.
//
// Why a thread of our own as well as a data-available listener: Cyclone
// delivers to a reader of the same process synchronously inside dds_write and
// calls its listener right there, so a slow or blocked handler would stall
// the publisher (two buses of one process, as in the contract tests, or a
// process subscribing to what it publishes), and a handler that publishes
// would recurse. Such samples wait in the reader's history for the delivery
// thread; samples from other processes are delivered on the receive thread
// (listener mode) or also by the delivery thread (waitset mode, a read
// condition per reader).
#include <algorithm>
#include <array>
#include <chrono>
#include <exception>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "callbacks.hpp"
#include "conversions.hpp"
#include "log.hpp"
#include "participant.hpp"
#include "qos.hpp"
#include "smcpc/transport/cyclonedds_bus.hpp"
#include "smcpc/transport/rate_limiter.hpp"
#include "write_scope.hpp"

namespace smcpc::transport {

using cyclonedds::index;

namespace {

// Samples per dds_take, and at most this many taken before delivering (a
// flood cannot keep the thread taking forever).
constexpr std::size_t kTakeBatch = 16;
constexpr std::size_t kMaxRound = 1024;

// Returns a loan even when converting a sample throws (std::bad_alloc).
class Loan {
 public:
  Loan(dds_entity_t reader, void** buf, dds_return_t n) : reader_(reader), buf_(buf), n_(n) {}
  ~Loan() {
    if (n_ > 0) dds_return_loan(reader_, buf_, n_);
  }
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;

 private:
  dds_entity_t reader_;
  void** buf_;
  dds_return_t n_;
};

template <typename T>
struct Pending {
  dds_time_t order;  // source timestamp, made non-decreasing per instance
  T sample;
};

// dds_take returns samples instance by instance (agent by agent), not in
// the order they were written. Put them back in write order by source
// timestamp, but never reorder within an instance (DDS's own guarantee):
// each instance's key is first raised to its running maximum, so a clock
// stepping back cannot swap two samples of one agent.
template <typename T>
void restore_write_order(std::vector<Pending<T>>& pending,
                         const std::vector<dds_instance_handle_t>& instances) {
  if (pending.size() < 2) return;  // the usual case: one sample per wake-up
  std::unordered_map<dds_instance_handle_t, dds_time_t> newest;
  for (std::size_t i = 0; i < pending.size(); ++i) {
    auto [it, first] = newest.try_emplace(instances[i], pending[i].order);
    if (!first) it->second = pending[i].order = std::max(it->second, pending[i].order);
  }
  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending<T>& a, const Pending<T>& b) { return a.order < b.order; });
}

}  // namespace

void CycloneDdsBus::open_reader(Topic topic) {
  bus::visit_topic(topic, [this]<typename T>(std::type_identity<T>) { create_reader<T>(); });
  start_delivery();
}

template <typename T>
void CycloneDdsBus::create_reader() {
  const Topic t = T::kTopic;
  // A routed topic with no partition to read: nothing is ever meant for
  // this bus, and a reader would land in the default partition (which a
  // secure run's permissions deny).
  if (reader_partitions(t).empty()) return;
  ensure_topic(t);
  const auto qos = cyclonedds::make_qos(t, options().qos[t]);
  const bool listen = options().delivery == Delivery::listener;
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_requested_incompatible_qos(listener, &Callbacks::requested_incompatible_qos<T>);
  if (listen) dds_lset_data_available(listener, &Callbacks::data_available<T>);
  // A reader in partitions (a route's, the run's) reads them through a
  // subscriber's QoS; one in the default partition is the participant's.
  dds_entity_t parent = participant_->handle();
  const auto partitions = reader_partitions(t);
  if (!(partitions.size() == 1 && partitions.front().empty())) {
    std::vector<const char*> names;
    names.reserve(partitions.size());
    for (const auto& partition : partitions) names.push_back(partition.c_str());
    const cyclonedds::QosPtr sq(dds_create_qos());
    dds_qset_partition(sq.get(), static_cast<uint32_t>(names.size()), names.data());
    parent = dds_create_subscriber(participant_->handle(), sq.get(), nullptr);
    if (parent < 0) {
      dds_delete_listener(listener);
      cyclonedds::check(parent, cyclonedds::cannot("create the subscriber of", t));
    }
  }
  // Published before the reader exists: its listener may fire at once.
  const dds_entity_t reader = dds_create_reader(parent, topics_[index(t)], qos.get(), listener);
  dds_delete_listener(listener);  // the reader keeps a copy
  cyclonedds::check(reader, cyclonedds::cannot("create the reader of", t));
  if (listen) {
    readers_[index(t)].store(reader, std::memory_order_release);
    // Samples that arrived before the store above found no reader to
    // drain: the delivery thread takes them (not this subscriber's thread).
    deferred_topics_.fetch_or(1U << index(t), std::memory_order_acq_rel);
    dds_set_guardcondition(deferred_, true);
    return;
  }
  // Triggered while the reader holds any sample, so no wake-up is lost.
  const dds_entity_t condition = dds_create_readcondition(reader, DDS_ANY_STATE);
  const dds_return_t rc =
      condition < 0 ? condition
                    : dds_waitset_attach(waitset_, condition, static_cast<dds_attach_t>(t));
  if (rc < 0) {
    dds_delete(reader);  // and its condition
    throw std::runtime_error(
        cyclonedds::error_text(cyclonedds::cannot("watch the reader of", t), rc));
  }
  readers_[index(t)].store(reader, std::memory_order_release);
}

void CycloneDdsBus::start_delivery() {
  std::lock_guard<std::mutex> lock(delivery_mutex_);
  if (!delivery_.joinable()) delivery_ = std::thread([this] { run_delivery(); });
}

void CycloneDdsBus::run_delivery() {
  std::array<dds_attach_t, bus::kTopicCount + 1> triggered{};
  while (!closing_.load(std::memory_order_acquire)) {
    // No timeout needed: the destructor wakes the waitset through its trigger.
    const dds_return_t n =
        dds_waitset_wait(waitset_, triggered.data(), triggered.size(), DDS_INFINITY);
    if (n < 0) {
      if (closing_.load(std::memory_order_acquire)) return;
      if (delivery_error_log_->tick() != 0) {
        cyclonedds::logger()->error("{}", cyclonedds::error_text("cyclonedds: waitset", n));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));  // no hot loop
      continue;
    }
    const auto count = std::min(static_cast<std::size_t>(n), triggered.size());
    for (std::size_t i = 0; i < count; ++i) {
      if (triggered[i] == kWakeUp || closing_.load(std::memory_order_acquire)) continue;
      if (triggered[i] == kDeferred) {
        drain_deferred();
      } else {
        drain(static_cast<Topic>(triggered[i]));
      }
    }
  }
}

void CycloneDdsBus::on_data_available(Topic topic) {
  if (closing_.load(std::memory_order_acquire)) return;
  if (cyclonedds::inside_write()) {
    deferred_topics_.fetch_or(1U << index(topic), std::memory_order_acq_rel);
    dds_set_guardcondition(deferred_, true);
    return;
  }
  drain(topic);
}

void CycloneDdsBus::drain_deferred() {
  // Lowered before the topics are taken: a topic deferred from here on
  // raises it again, so none is left behind.
  dds_set_guardcondition(deferred_, false);
  const unsigned topics = deferred_topics_.exchange(0, std::memory_order_acq_rel);
  for (const Topic t : bus::kTopics) {
    if ((topics & (1U << index(t))) != 0) drain(t);
  }
}

void CycloneDdsBus::drain(Topic topic) {
  const dds_entity_t reader = readers_[index(topic)].load(std::memory_order_acquire);
  if (reader <= 0) return;
  const std::lock_guard<std::mutex> lock(drain_mutex_[index(topic)]);
  try {
    bus::visit_topic(topic, [&]<typename T>(std::type_identity<T>) { drain<T>(reader); });
  } catch (const std::exception& e) {
    if (const auto n = delivery_error_log_->tick()) {
      cyclonedds::logger()->error("cyclonedds: delivery on '{}' failed {} time(s): {}",
                                  topic_name(topic), n, e.what());
    }
    // The read condition stays triggered while samples remain: no hot loop.
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

template <typename T>
void CycloneDdsBus::drain(Entity reader) {
  using Wire = typename cyclonedds::WireTraits<T>::Wire;
  const Topic t = T::kTopic;
  std::vector<Pending<T>> pending;
  std::vector<dds_instance_handle_t> instances;
  bool empty = false;
  while (!empty) {
    pending.clear();
    instances.clear();
    while (pending.size() < kMaxRound) {
      void* buf[kTakeBatch] = {};  // buf[0] == NULL: Cyclone lends its samples
      dds_sample_info_t info[kTakeBatch];
      const dds_return_t n = dds_take(reader, buf, info, kTakeBatch, kTakeBatch);
      if (n < 0) {
        if (closing_.load(std::memory_order_acquire)) return;
        throw std::runtime_error(cyclonedds::error_text("dds_take", n));
      }
      if (n == 0) {
        empty = true;
        break;
      }
      // Convert (copying the sequences) before the loan goes back; no
      // handler runs while it is out.
      const Loan loan(reader, buf, n);
      for (dds_return_t i = 0; i < n; ++i) {
        // Invalid data: dispose/unregister notices (e.g. a deleted writer).
        if (!info[i].valid_data) continue;
        pending.push_back(
            {info[i].source_timestamp, cyclonedds::from_wire(*static_cast<const Wire*>(buf[i]))});
        instances.push_back(info[i].instance_handle);
      }
    }
    restore_write_order(pending, instances);
    for (const auto& p : pending) {
      // One failing handler must not cost the rest of the round.
      try {
        deliver(p.sample);
      } catch (const std::exception& e) {
        if (const auto k = delivery_error_log_->tick()) {
          cyclonedds::logger()->error("cyclonedds: a handler of '{}' threw {} time(s): {}",
                                      topic_name(t), k, e.what());
        }
      } catch (...) {
        if (const auto k = delivery_error_log_->tick()) {
          cyclonedds::logger()->error("cyclonedds: a handler of '{}' threw {} time(s)",
                                      topic_name(t), k);
        }
      }
    }
  }
}

}  // namespace smcpc::transport
