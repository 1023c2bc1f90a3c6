// fastdds_raw_pingpong: the raw Fast DDS baseline for tools/bench-transport.
// The same pose-sized samples, QoS and loopback profile as smcpc's Fast DDS
// backend, written straight against the vendor API (listener delivery), so
// that the benchmark's ratio measures what our transport layer adds.
//
//   fastdds_raw_pingpong PROFILE.xml DOMAIN pong SECONDS
//   fastdds_raw_pingpong PROFILE.xml DOMAIN ping COUNT
//   fastdds_raw_pingpong PROFILE.xml DOMAIN flood COUNT   (throughput: COUNT poses back to back)

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "ActuationSamplePubSubTypes.h"
#include "PoseSamplePubSubTypes.h"
#include "ping_chain.hpp"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

// Keep-last depth: as smcpc's bench, deep enough that a flood overwrites
// nothing (ping uses the default 16).
int g_depth = 16;

template <typename Q>
void qos(Q& q) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = g_depth;
  q.resource_limits().max_samples_per_instance = g_depth;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples = g_depth;
  q.data_sharing().off();
}

template <typename T>
class Listener : public fdds::DataReaderListener {
 public:
  explicit Listener(std::function<void(const T&)> f) : f_(std::move(f)) {}
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) f_(sample_);
    }
  }

 private:
  std::function<void(const T&)> f_;
  T sample_;
};

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(
        stderr,
        "usage: fastdds_raw_pingpong PROFILE.xml DOMAIN ping COUNT | flood COUNT | pong SECONDS\n");
    return 2;
  }
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pq;
  if (factory->load_XML_profiles_file(argv[1]) != ReturnCode_t::RETCODE_OK ||
      factory->get_participant_qos_from_profile("smcpc_loopback", pq) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "cannot load profile smcpc_loopback from %s\n", argv[1]);
    return 1;
  }
  auto* p = factory->create_participant(std::atoi(argv[2]), pq);
  const std::string role = argv[3];
  if (role != "ping") g_depth = 200000;
  fdds::TypeSupport pose_type(new smcpc::msg::PoseSamplePubSubType());
  fdds::TypeSupport act_type(new smcpc::msg::ActuationSamplePubSubType());
  pose_type.register_type(p);
  act_type.register_type(p);
  auto* pose_topic =
      p->create_topic("smcpc_pose", pose_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* act_topic =
      p->create_topic("smcpc_actuation", act_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  auto* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  qos(wq);
  wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  qos(rq);
  int rc = 0;
  if (role == "pong") {
    auto* w = pub->create_datawriter(act_topic, wq);
    smcpc::msg::ActuationSample answer;
    long flooded = 0;
    Clock::time_point first;
    Listener<smcpc::msg::PoseSample> l([&](const smcpc::msg::PoseSample& s) {
      if (s.agent() == 1) {  // flood: count; x carries the total
        if (flooded++ == 0) first = Clock::now();
        if (flooded != static_cast<long>(s.x())) return;
        answer.agent(1);
        answer.step(flooded);
        answer.fx(std::chrono::duration<double>(Clock::now() - first).count());
        flooded = 0;
        w->write(&answer);
        return;
      }
      answer.agent(s.agent());
      answer.step(s.step());
      answer.fx(s.x());
      w->write(&answer);
    });
    auto* r = sub->create_datareader(pose_topic, rq, &l);
    std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(argv[4])));
    sub->delete_datareader(r);
  } else {
    auto* w = pub->create_datawriter(pose_topic, wq);
    smcpc::msg::PoseSample ping;
    smcpc::bench::PingChain chain(
        [&](long i) {
          ping.agent(0);
          ping.step(i);
          w->write(&ping);
        },
        std::atoi(argv[4]));
    std::atomic<double> took{-1.0};
    Listener<smcpc::msg::ActuationSample> l([&](const smcpc::msg::ActuationSample& s) {
      if (s.agent() == 1) {
        took.store(s.fx());
      } else {
        chain.on_answer(s.step());
      }
    });
    auto* r = sub->create_datareader(act_topic, rq, &l);
    fdds::PublicationMatchedStatus pm;
    fdds::SubscriptionMatchedStatus sm;
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    do {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      w->get_publication_matched_status(pm);
      r->get_subscription_matched_status(sm);
    } while ((pm.current_count < 1 || sm.current_count < 1) && Clock::now() < deadline);
    if (role == "flood") {
      const long n = std::atol(argv[4]);
      const auto t0 = Clock::now();
      ping.agent(1);
      ping.x(static_cast<double>(n));
      for (long i = 0; i < n; ++i) {
        ping.step(i);
        w->write(&ping);
      }
      while (took.load() < 0 && Clock::now() - t0 < std::chrono::seconds(60))
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      if (took.load() > 0) {
        std::printf("samples_per_s=%.0f samples=%ld\n", static_cast<double>(n) / took.load(), n);
      } else {
        rc = 3;
      }
    } else if (chain.run(std::chrono::milliseconds(2000))) {
      chain.print();
    } else {
      rc = 3;
    }
    sub->delete_datareader(r);
  }
  p->delete_contained_entities();
  factory->delete_participant(p);
  return rc;
}
