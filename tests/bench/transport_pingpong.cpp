// transport_pingpong: round-trip latency and sustained throughput of a
// pose-sized sample through our bus (any backend, or two different ones).
//
//   transport_pingpong --vendor V --domain D --role pong [--seconds S] [--delivery waitset]
//   transport_pingpong --vendor V --domain D --role ping --mode rtt [--count N]
//   transport_pingpong --vendor V --domain D --role ping --mode throughput [--count N]
//   transport_pingpong --domain D --make-security DIR
//
// --make-security writes a DDS Security directory (lib/security) with two
// identities, ping and pong, each granted every topic in the default
// partition; --security DIR then runs either role with its identity.
//
// rtt: ping publishes a PoseSample, pong answers with a pose-sized
// ActuationSample of the same step, and the next ping leaves from the
// handler of that answer (ping_chain.hpp); prints rtt_median_us and
// rtt_p99_us.
// throughput: ping publishes N poses back to back (reliable, keep-last N so
// none is overwritten); pong counts them and reports, on the status topic,
// how long the N took; prints samples_per_s.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "ping_chain.hpp"
#include "smcpc/security/keyed_name.hpp"
#include "smcpc/security/security_dir.hpp"
#include "smcpc/transport/factory.hpp"

namespace {

using namespace smcpc;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

struct Args {
  std::string vendor, role, mode = "rtt";
  int domain = 0, count = 5000;
  double seconds = 60;
  bool waitset = false;  // --delivery waitset|listener
  std::string make_security, security;
};

int make_security(const Args& a) {
  security::Plan plan;
  plan.domain_id = a.domain;
  for (const char* role : {"ping", "pong"}) {
    security::Member m;
    m.id = role;
    for (transport::Topic t : bus::kTopics) {
      m.publish.push_back({std::string(transport::topic_name(t)), {}});
      m.subscribe.push_back({std::string(transport::topic_name(t)), {}});
    }
    plan.members.push_back(std::move(m));
  }
  plan.subject_key = security::random_hex(16);
  security::write_security_dir(plan, a.make_security);
  return 0;
}

bool matched(transport::DdsBus& bus, transport::Topic out, transport::Topic in) {
  return bus.wait_for_readers(out, 1, 30s) && bus.wait_for_writers(in, 1, 30s);
}

int pong(transport::DdsBus& bus, const Args& a) {
  std::atomic<long> received{0};
  std::atomic<bool> done{false};
  Clock::time_point first{};
  bus.subscribe(bus::Handler<bus::PoseSample>([&](const bus::PoseSample& p) {
    if (p.agent == 0) {  // rtt: answer at once
      bus.publish(bus::ActuationSample{0, p.step, p.x, p.y, p.phi});
    } else {  // throughput: count; the last one carries the total in step
      if (received.fetch_add(1) == 0) first = Clock::now();
      if (received.load() == static_cast<long>(p.x)) {
        const double took = std::chrono::duration<double>(Clock::now() - first).count();
        bus.publish(bus::StatusSample{
            "pong", received.load(), bus::StatusSample::State::running, 0, 0, 0, took, 0.0, {}});
        received.store(0);
      }
    }
  }));
  bus.subscribe(bus::Handler<bus::StatusSample>([&](const bus::StatusSample& s) {
    if (s.process == "ping-bye") done.store(true);
  }));
  const auto deadline = Clock::now() + std::chrono::duration<double>(a.seconds);
  while (!done.load() && Clock::now() < deadline) std::this_thread::sleep_for(5ms);
  if (!done.load())
    std::fprintf(stderr, "pong: %ld samples of a flood had arrived\n", received.load());
  return done.load() ? 0 : 3;
}

int ping_rtt(transport::DdsBus& bus, const Args& a) {
  bench::PingChain chain(
      [&](long i) {
        bus.publish(bus::PoseSample{0, i, 0.1 * static_cast<double>(i), 0.2, 0.3});
      },
      a.count);
  bus.subscribe(bus::Handler<bus::ActuationSample>(
      [&](const bus::ActuationSample& s) { chain.on_answer(s.step); }));
  if (!matched(bus, transport::Topic::pose, transport::Topic::actuation)) {
    std::fprintf(stderr, "transport_pingpong: the pong did not match within 30 s\n");
    return 3;
  }
  if (!chain.run(2000ms)) return 3;
  chain.print();
  return 0;
}

int ping_throughput(transport::DdsBus& bus, const Args& a) {
  std::atomic<double> took{-1.0};
  bus.subscribe(bus::Handler<bus::StatusSample>([&](const bus::StatusSample& s) {
    if (s.process == "pong" && s.step == a.count) took.store(s.latency_s);
  }));
  if (!matched(bus, transport::Topic::pose, transport::Topic::status)) {
    std::fprintf(stderr, "transport_pingpong: the pong did not match within 30 s\n");
    return 3;
  }
  const auto t0 = Clock::now();
  // Bounded in time too: a reliable write blocks while a gone reader's
  // history is full.
  for (int i = 0; i < a.count && Clock::now() - t0 < 60s; ++i)
    bus.publish(bus::PoseSample{1, i, static_cast<double>(a.count), 0.2, 0.3});
  const double publishing = std::chrono::duration<double>(Clock::now() - t0).count();
  while (took.load() < 0 && Clock::now() - t0 < 60s) std::this_thread::sleep_for(1ms);
  if (took.load() < 0) {
    std::fprintf(stderr, "transport_pingpong: the pong did not report %d samples within 60 s\n",
                 a.count);
    return 3;
  }
  std::printf("samples_per_s=%.0f samples=%d publish_rate=%.0f\n", a.count / took.load(), a.count,
              a.count / publishing);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--vendor")
      a.vendor = v;
    else if (k == "--role")
      a.role = v;
    else if (k == "--mode")
      a.mode = v;
    else if (k == "--domain")
      a.domain = std::atoi(v.c_str());
    else if (k == "--count")
      a.count = std::atoi(v.c_str());
    else if (k == "--seconds")
      a.seconds = std::atof(v.c_str());
    else if (k == "--delivery")
      a.waitset = v == "waitset";
    else if (k == "--make-security")
      a.make_security = v;
    else if (k == "--security")
      a.security = v;
  }
  transport::DdsOptions o;
  o.domain_id = a.domain;
  try {
    if (!a.make_security.empty()) return make_security(a);
    if (!a.security.empty()) {
      const auto f = security::identity_files(a.security, a.role);
      o.security = transport::SecurityFiles{f.identity_ca.string(), f.identity_certificate.string(),
                                            f.private_key.string(), f.permissions_ca.string(),
                                            f.governance.string(),  f.permissions.string()};
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport_pingpong: %s\n", e.what());
    return 1;
  }
  o.delivery = a.waitset ? transport::Delivery::waitset : transport::Delivery::listener;
  o.qos = transport::QosPolicy::defaults(
      std::max(16, a.mode == "throughput" || a.role == "pong" ? 200000 : 16));
  try {
    auto bus = transport::make_dds_bus(a.vendor, o);
    int rc = 0;
    if (a.role == "pong") {
      rc = pong(*bus, a);
    } else {
      rc = a.mode == "rtt" ? ping_rtt(*bus, a) : ping_throughput(*bus, a);
      for (int n = 0; n < 5; ++n) {
        bus->publish(bus::StatusSample{
            "ping-bye", 0, bus::StatusSample::State::stopping, 0, 0, 0, 0, 0.0, {}});
        std::this_thread::sleep_for(20ms);
      }
    }
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport_pingpong: %s\n", e.what());
    return 1;
  }
}
