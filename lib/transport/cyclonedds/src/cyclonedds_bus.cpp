// CycloneDdsBus: construction, writers, matching and shutdown. Readers and
// the delivery thread are in readers.cpp.
#include "smcpc/transport/cyclonedds_bus.hpp"
#include "smcpc/transport/network_profiles.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <type_traits>
#include <utility>

#include "callbacks.hpp"
#include "conversions.hpp"
#include "handshake_failures.hpp"
#include "log.hpp"
#include "participant.hpp"
#include "qos.hpp"
#include "smcpc/transport/rate_limiter.hpp"
#include "write_scope.hpp"

namespace smcpc::transport {

static_assert(std::is_same_v<dds_entity_t, std::int32_t>,
              "cyclonedds_bus.hpp stores dds_entity_t as std::int32_t");

using cyclonedds::index;

std::unique_ptr<DdsBus> make_cyclonedds_bus(const DdsOptions& options) {
  // Before the participant: its handshakes log their failures.
  if (options.security) cyclonedds::count_handshake_failures();
  return std::make_unique<CycloneDdsBus>(options);
}

std::optional<std::uint64_t> CycloneDdsBus::rejected_participants() const {
  if (!options().security) return std::nullopt;
  return cyclonedds::handshake_failures(options().domain_id);
}

CycloneDdsBus::CycloneDdsBus(const DdsOptions& options)
    : ImplementWrites("cyclonedds", options),
      participant_(std::make_unique<cyclonedds::Participant>(
          options.domain_id, options.loopback_only, cyclonedds_config(options.lan),
          options.security)),
      write_failure_log_(std::make_unique<RateLimiter>()),
      delivery_error_log_(std::make_unique<RateLimiter>()),
      qos_log_(std::make_unique<RateLimiter>()) {
  bus::for_each_sample([&]<typename T>(std::type_identity<T>) { create_writer<T>(options); });
  // Attached to itself so that the destructor can wake the delivery thread.
  waitset_ = cyclonedds::check(dds_create_waitset(participant_->handle()),
                               "cyclonedds: cannot create a waitset");
  cyclonedds::check(dds_waitset_attach(waitset_, waitset_, kWakeUp),
                    "cyclonedds: cannot attach the waitset to itself");
  deferred_ = cyclonedds::check(dds_create_guardcondition(participant_->handle()),
                                "cyclonedds: cannot create a guard condition");
  cyclonedds::check(dds_waitset_attach(waitset_, deferred_, kDeferred),
                    "cyclonedds: cannot attach the guard condition");
}

CycloneDdsBus::~CycloneDdsBus() {
  // Stop delivery first, so that no handler runs on a half-destroyed object,
  // then delete the participant with everything in it (Cyclone waits for
  // listener callbacks in progress), then release the domain.
  closing_.store(true, std::memory_order_release);
  if (delivery_.joinable()) {
    dds_waitset_set_trigger(waitset_, true);
    delivery_.join();
  }
  participant_->close();
}

// At the first writer or reader of the topic: under DDS Security Cyclone
// refuses to create a topic the permissions grant neither way.
void CycloneDdsBus::ensure_topic(Topic t) {
  if (topics_[index(t)] > 0) return;
  const dds_topic_descriptor_t* descriptor = nullptr;
  bus::visit_topic(t, [&]<typename T>(std::type_identity<T>) {
    descriptor = cyclonedds::WireTraits<T>::descriptor();
  });
  const auto qos = cyclonedds::make_qos(t, options().qos[t]);
  const std::string name(dds_topic_name(t));
  topics_[index(t)] = cyclonedds::check(
      dds_create_topic(participant_->handle(), descriptor, name.c_str(), qos.get(), nullptr),
      cyclonedds::cannot("create topic", t));
}

template <typename T>
void CycloneDdsBus::create_writer(const DdsOptions& options) {
  const Topic t = T::kTopic;
  const auto partitions = writer_partitions(t);
  if (partitions.empty()) return;
  ensure_topic(t);
  const auto qos = cyclonedds::make_qos(t, options.qos[t]);
  for (const auto& partition : partitions) {
    // A partition is a publisher's QoS: a publisher per routed writer.
    dds_entity_t parent = participant_->handle();
    if (!partition.empty()) {
      const cyclonedds::QosPtr pq(dds_create_qos());
      dds_qset_partition1(pq.get(), partition.c_str());
      parent = cyclonedds::check(dds_create_publisher(participant_->handle(), pq.get(), nullptr),
                                 cyclonedds::cannot("create the publisher of", t));
    }
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_offered_incompatible_qos(listener, &Callbacks::offered_incompatible_qos<T>);
    const dds_entity_t writer = dds_create_writer(parent, topics_[index(t)], qos.get(), listener);
    dds_delete_listener(listener);  // the writer keeps a copy
    writers_[index(t)].push_back(
        cyclonedds::check(writer, cyclonedds::cannot("create the writer of", t)));
  }
}

template <typename T>
void CycloneDdsBus::write_sample(const T& sample, std::size_t writer) {
  const Topic t = T::kTopic;
  const auto wire = cyclonedds::to_wire(sample);
  const cyclonedds::WriteScope scope;
  const dds_return_t rc = dds_write(writers_[index(t)][writer], cyclonedds::wire_data(wire));
  if (rc < 0) note_write_failure(t, rc);
}

void CycloneDdsBus::note_write_failure(Topic topic, std::int32_t rc) {
  if (const auto n = write_failure_log_->tick()) {
    cyclonedds::logger()->warn("cyclonedds: {} write(s) failed, latest on '{}': {} ({} in all)", n,
                               topic_name(topic), dds_strretcode(rc), write_failure_log_->total());
  }
}

std::uint64_t CycloneDdsBus::write_failures() const {
  return write_failure_log_->total();
}

// current_count includes this bus's own endpoint of the other kind when it
// has one (its reader of a topic matches its own writer): the DdsBus
// contract counts every match, as the Fast DDS backend does.
int CycloneDdsBus::matched_readers(Topic topic) const {
  int n = 0;
  for (const Entity w : writers_[index(topic)]) {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(w, &st) == 0) n += static_cast<int>(st.current_count);
  }
  return n;
}

bool CycloneDdsBus::flush(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  bool all = true;
  for (const auto& topic_writers : writers_) {
    for (const Entity w : topic_writers) {
      const auto left =
          std::max(std::chrono::nanoseconds(0), end - std::chrono::steady_clock::now());
      all =
          dds_wait_for_acks(w, static_cast<dds_duration_t>(left.count())) == DDS_RETCODE_OK && all;
    }
  }
  return all;
}

int CycloneDdsBus::matched_writers(Topic topic) const {
  const dds_entity_t reader = readers_[index(topic)].load(std::memory_order_acquire);
  if (reader <= 0) return 0;
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader, &st) < 0) return 0;
  return static_cast<int>(st.current_count);
}

}  // namespace smcpc::transport
