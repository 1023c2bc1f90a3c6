#include "smcpc/transport/fastdds_bus.hpp"

#include <spdlog/spdlog.h>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <type_traits>
#include <vector>

#include "conversions.hpp"
#include "participant.hpp"
#include "smcpc/transport/rate_limiter.hpp"

namespace smcpc::transport {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::types::ReturnCode_t;

Duration_t seconds(double s) {
  return Duration_t(static_cast<long double>(s));
}

// Keyed topics: the default max_instances (10) would refuse an 11th agent.
constexpr int32_t kMaxInstances = 4096;

template <typename Q>
void apply_qos(Q& q, const TopicQos& t) {
  q.reliability().kind =
      t.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.reliability().max_blocking_time = seconds(0.1);
  q.durability().kind =
      t.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = t.depth;
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = t.depth;
  q.resource_limits().max_samples = kMaxInstances * t.depth;
  if (t.deadline_s > 0) q.deadline().period = seconds(t.deadline_s);
  if (t.liveliness_s > 0) {
    q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = seconds(t.liveliness_s);
    // Fast DDS refuses a finite lease with the default (infinite) announcement period.
    q.liveliness().announcement_period = seconds(t.liveliness_s / 3.0);
  }
  // No data sharing: nothing in /dev/shm, the same path as to other vendors.
  q.data_sharing().off();
}

// Takes every available sample of one reader, converts it and hands it to
// `sink`. Runs on the bus's delivery thread only.
template <typename Wire, typename Domain>
class Drain {
 public:
  explicit Drain(std::function<void(const Domain&)> sink) : sink_(std::move(sink)) {}
  void operator()(dds::DataReader* reader) {
    dds::SampleInfo info;
    while (reader->take_next_sample(&wire_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // dispose / unregister notifications
      fastdds::from_wire(wire_, domain_);
      sink_(domain_);
    }
  }

 private:
  std::function<void(const Domain&)> sink_;
  Wire wire_;  // reused: its sequences keep their capacity
  Domain domain_;
};

// Listener delivery: drains on Fast DDS's receive thread.
class DrainListener final : public dds::DataReaderListener {
 public:
  explicit DrainListener(std::function<void(dds::DataReader*)> drain) : drain_(std::move(drain)) {}
  void on_data_available(dds::DataReader* reader) override { drain_(reader); }

 private:
  std::function<void(dds::DataReader*)> drain_;
};

// Counts the remote participants DDS Security turned away (logged once
// each: a wrong CA, forged permissions, an expired certificate), and keeps
// the handshakes still open: Fast DDS 2.9 now and then never completes the
// one of a pair of its participants, without a word (docs/security.md).
class AuthenticationListener final : public dds::DomainParticipantListener {
 public:
  using Clock = std::chrono::steady_clock;
  std::atomic<std::uint64_t> rejected{0};

  void on_participant_discovery(
      dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::lock_guard<std::mutex> lock(mutex_);
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT:
        // Authentication may have come first: keep what it said.
        handshakes_.try_emplace(info.info.m_guid, Handshake{Clock::now()});
        break;
      case Status::REMOVED_PARTICIPANT:
      case Status::DROPPED_PARTICIPANT:
        handshakes_.erase(info.info.m_guid);
        break;
      default:
        break;
    }
  }

  void onParticipantAuthentication(
      dds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      auto& h = handshakes_.try_emplace(info.guid, Handshake{Clock::now()}).first->second;
      h.closed = true;
    }
    if (info.status != Info::UNAUTHORIZED_PARTICIPANT) return;
    const auto n = ++rejected;
    spdlog::warn("[transport.fastdds] DDS Security refused a participant ({} in all)", n);
  }

  int open_for(std::chrono::nanoseconds age) const {
    const auto before = Clock::now() - age;
    const std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (const auto& [guid, h] : handshakes_) {
      if (!h.closed && h.discovered <= before) ++n;
    }
    return n;
  }

  // A new participant has handshakes of its own.
  void forget() {
    const std::lock_guard<std::mutex> lock(mutex_);
    handshakes_.clear();
  }

 private:
  struct Handshake {
    Clock::time_point discovered;
    bool closed = false;  // authorized or refused
  };
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, Handshake> handshakes_;
};

// One topic with its writers (one per partition written, DdsBus::
// writer_partitions()) and, once subscribed, its reader.
template <typename Domain>
struct Endpoint {
  using Wire = typename fastdds::WireTraits<Domain>::Wire;
  using PubSub = typename fastdds::WireTraits<Domain>::PubSub;
  dds::Topic* topic = nullptr;
  std::vector<dds::DataWriter*> writers;
  dds::DataReader* reader = nullptr;
  std::unique_ptr<DrainListener> listener;
};

class FastDdsBus final : public ImplementWrites<FastDdsBus> {
 public:
  explicit FastDdsBus(const DdsOptions& options) : ImplementWrites("fastdds", options) {
    if (options.domain_id < 0 || options.domain_id > 232) {
      throw std::invalid_argument("fastdds: domain_id " + std::to_string(options.domain_id) +
                                  " is outside 0..232");
    }
    begin({});
  }

  ~FastDdsBus() override { shutdown(); }

  int matched_readers(Topic t) const override {
    int n = 0;
    visit(*this, t, [&](const auto& e) {
      for (const dds::DataWriter* w : e.writers) {
        dds::PublicationMatchedStatus st;
        if (w->get_publication_matched_status(st) == ReturnCode_t::RETCODE_OK) {
          n += st.current_count;
        }
      }
    });
    return n;
  }

  int matched_writers(Topic t) const override {
    dds::SubscriptionMatchedStatus st;
    const dds::DataReader* r = reader_of(t);
    if (r == nullptr || r->get_subscription_matched_status(st) != ReturnCode_t::RETCODE_OK)
      return 0;
    return st.current_count;
  }

  std::uint64_t write_failures() const { return write_failures_.total(); }

  std::optional<std::uint64_t> rejected_participants() const override {
    if (!options().security) return std::nullopt;
    return authentication_.rejected.load();
  }

  int stalled_handshakes(std::chrono::nanoseconds age) const override {
    // Without security no handshake ever closes: nothing to tell.
    return options().security ? authentication_.open_for(age) : 0;
  }

  bool renew_participant() override {
    if (!options().security) return false;
    std::array<bool, bus::kTopicCount> readers{};
    for (const Topic t : bus::kTopics) readers[bus::index(t)] = reader_of(t) != nullptr;
    shutdown();
    endpoints_ = bus::PerSampleTuple<Endpoint>{};
    pending_.clear();
    authentication_.forget();
    running_.store(true);
    begin(readers);
    return true;
  }

  bool flush(std::chrono::milliseconds timeout) override {
    const auto end = std::chrono::steady_clock::now() + timeout;
    bool all = true;
    for (Topic t : bus::kTopics) {
      std::vector<dds::DataWriter*> writers;
      visit(*this, t, [&](auto& e) { writers = e.writers; });
      for (dds::DataWriter* w : writers) {
        const auto left =
            std::max(std::chrono::nanoseconds(0), end - std::chrono::steady_clock::now());
        const auto ns = left.count();
        const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ns / 1000000000),
                                               static_cast<std::uint32_t>(ns % 1000000000));
        all = w->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK && all;
      }
    }
    return all;
  }

  // ImplementWrites' hook (this class is private to this file).
  template <typename T>
  void write_sample(const T& s, std::size_t writer) {
    send(endpoint<T>(), s, writer);
  }

 protected:
  void open_reader(Topic t) override {
    visit(*this, t, [&](auto& e) { attach(e); });
  }

 private:
  [[noreturn]] static void fail(const std::string& what) {
    throw std::runtime_error("fastdds: cannot create the " + what);
  }

  // The participant and every writer, the readers of `readers`, and the
  // delivery thread: at construction, and again in renew_participant().
  void begin(const std::array<bool, bus::kTopicCount>& readers) {
    participant_ = fastdds::create_participant(options(), &authentication_);
    try {
      publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
      subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
      if (publisher_ == nullptr || subscriber_ == nullptr) fail("publisher/subscriber");
      bus::for_each_sample([this]<typename T>(std::type_identity<T>) { open(endpoint<T>()); });
      for (const Topic t : bus::kTopics) {
        if (readers[bus::index(t)]) open_reader(t);
      }
      waitset_.attach_condition(wake_);
    } catch (...) {
      shutdown();
      throw;
    }
    delivery_ = std::thread([this] { deliver_loop(); });
  }
  // Under DDS Security the likeliest reason an endpoint is refused.
  std::string permission_hint() const {
    return options().security ? " (not granted by " + options().security->permissions + "?)" : "";
  }

  // The topic (and its type) at the first writer or reader: a bus creates
  // only the topics it uses, as DDS Security permissions require.
  template <typename Domain>
  void ensure_topic(Endpoint<Domain>& e) {
    if (e.topic != nullptr) return;
    const Topic t = Domain::kTopic;
    dds::TypeSupport type(new typename Endpoint<Domain>::PubSub());
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      fail("type of " + std::string(topic_name(t)));
    e.topic = participant_->create_topic(std::string(dds_topic_name(t)), type.get_type_name(),
                                         dds::TOPIC_QOS_DEFAULT);
    if (e.topic == nullptr) fail("topic " + std::string(topic_name(t)));
  }

  template <typename Domain>
  void open(Endpoint<Domain>& e) {
    const Topic t = Domain::kTopic;
    const auto partitions = writer_partitions(t);
    if (partitions.empty()) return;
    ensure_topic(e);
    dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
    apply_qos(q, options().qos[t]);
    q.reliable_writer_qos().times.heartbeatPeriod = seconds(options().qos.heartbeat_s);
    for (const auto& partition : partitions) {
      // A partition is a publisher's QoS: a publisher per routed writer.
      dds::Publisher* publisher = publisher_;
      if (!partition.empty()) {
        dds::PublisherQos pq = dds::PUBLISHER_QOS_DEFAULT;
        pq.partition().push_back(partition.c_str());
        publisher = participant_->create_publisher(pq);
        if (publisher == nullptr) fail("publisher of partition '" + partition + "'");
      }
      dds::DataWriter* w =
          publisher->create_datawriter(e.topic, q, nullptr, dds::StatusMask::none());
      if (w == nullptr) fail("writer of " + std::string(topic_name(t)) + permission_hint());
      e.writers.push_back(w);
    }
  }

  // The subscriber of topic t's reader: the shared one (the default
  // partition), or one reading the topic's partitions (a route's, the run's).
  dds::Subscriber* subscriber_for(Topic t) {
    const auto partitions = reader_partitions(t);
    if (partitions.size() == 1 && partitions.front().empty()) return subscriber_;
    dds::SubscriberQos sq = dds::SUBSCRIBER_QOS_DEFAULT;
    for (const auto& partition : partitions) sq.partition().push_back(partition.c_str());
    dds::Subscriber* sub = participant_->create_subscriber(sq);
    if (sub == nullptr) fail("subscriber of " + std::string(topic_name(t)));
    return sub;
  }

  // Listener delivery drains on the receive thread. Waitset delivery: the
  // reader has no listener, its samples wait in its history (keep-last depth)
  // until the delivery thread takes them, so a slow handler neither stalls
  // Fast DDS's receive thread nor escapes the history bound.
  template <typename Domain>
  void attach(Endpoint<Domain>& e) {
    const Topic t = Domain::kTopic;
    // A routed topic with no partition to read: nothing is ever meant for
    // this bus, and a reader would land in the default partition (which a
    // secure run's permissions deny).
    if (reader_partitions(t).empty()) return;
    ensure_topic(e);
    dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
    apply_qos(q, options().qos[t]);
    auto drain = std::make_shared<Drain<typename Endpoint<Domain>::Wire, Domain>>(
        [this](const Domain& d) { deliver(d); });
    dds::Subscriber* subscriber = subscriber_for(t);
    if (options().delivery == Delivery::listener) {
      e.listener = std::make_unique<DrainListener>([drain](dds::DataReader* r) { (*drain)(r); });
      e.reader = subscriber->create_datareader(e.topic, q, e.listener.get(),
                                               dds::StatusMask::data_available());
      if (e.reader == nullptr) fail("reader of " + std::string(topic_name(t)) + permission_hint());
      return;
    }
    e.reader = subscriber->create_datareader(e.topic, q, nullptr, dds::StatusMask::none());
    if (e.reader == nullptr) fail("reader of " + std::string(topic_name(t)) + permission_hint());
    e.reader->get_statuscondition().set_enabled_statuses(dds::StatusMask::data_available());
    dds::DataReader* reader = e.reader;
    {
      std::lock_guard<std::mutex> lock(pending_mutex_);
      pending_.push_back({reader, [drain, reader] { (*drain)(reader); }});
    }
    wake_.set_trigger_value(true);
  }

  struct Source {
    dds::DataReader* reader;
    std::function<void()> drain;
  };

  void deliver_loop() {
    std::vector<Source> sources;
    dds::ConditionSeq active;
    while (running_.load()) {
      waitset_.wait(active, seconds(0.1));
      wake_.set_trigger_value(false);
      {
        std::lock_guard<std::mutex> lock(pending_mutex_);
        for (auto& src : pending_) {
          waitset_.attach_condition(src.reader->get_statuscondition());
          sources.push_back(std::move(src));
        }
        pending_.clear();
      }
      for (auto& src : sources) src.drain();
    }
    for (auto& src : sources) waitset_.detach_condition(src.reader->get_statuscondition());
  }

  template <typename Domain>
  void send(Endpoint<Domain>& e, const Domain& d, std::size_t writer) {
    typename Endpoint<Domain>::Wire w;
    fastdds::to_wire(d, w);
    if (!e.writers[writer]->write(&w)) {
      if (write_failures_.tick() != 0) {
        spdlog::warn("[transport.fastdds] write failed on topic='{}' ({} failures in all)",
                     bus::topic_key(Domain::kTopic), write_failures_.total());
      }
    }
  }

  template <typename T>
  Endpoint<T>& endpoint() {
    return std::get<Endpoint<T>>(endpoints_);
  }

  // Calls f with the endpoint of topic t.
  template <typename Self, typename F>
  static void visit(Self& self, Topic t, F&& f) {
    bus::visit_topic(
        t, [&]<typename T>(std::type_identity<T>) { f(std::get<Endpoint<T>>(self.endpoints_)); });
  }

  const dds::DataReader* reader_of(Topic t) const {
    const dds::DataReader* r = nullptr;
    visit(*this, t, [&](const auto& e) { r = e.reader; });
    return r;
  }

  void shutdown() {
    running_.store(false);
    wake_.set_trigger_value(true);
    if (delivery_.joinable()) delivery_.join();
    if (participant_ == nullptr) return;
    waitset_.detach_condition(wake_);
    // The delivery thread has stopped: no take() runs while entities go.
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  // Before the participant: it calls into this until deleted.
  AuthenticationListener authentication_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  bus::PerSampleTuple<Endpoint> endpoints_;
  dds::WaitSet waitset_;
  dds::GuardCondition wake_;
  std::mutex pending_mutex_;
  std::vector<Source> pending_;
  std::atomic<bool> running_{true};
  std::thread delivery_;
  RateLimiter write_failures_;
};

}  // namespace

std::unique_ptr<DdsBus> make_fastdds_bus(const DdsOptions& options) {
  return std::make_unique<FastDdsBus>(options);
}

}  // namespace smcpc::transport
