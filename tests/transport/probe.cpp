// transport_probe: one side of a process-level transport test.
//
//   transport_probe --vendor V --domain D --role pub|sub [--count N] [--timeout S]
//
// The publisher waits until a reader has matched every topic, publishes N
// samples of every topic type (deterministic values), and waits for the
// subscriber's acknowledgement on the status topic, so status crosses in
// both directions. The subscriber checks
// every sample exactly (values, count, order per agent), then acknowledges.
// Exit codes: 0 success, 1 wrong or missing data, 2 usage, 3 timeout (the
// message says what it waited for), 4 stopped by SIGINT/SIGTERM (cleanly).

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "smcpc/transport/factory.hpp"

namespace {

using namespace smcpc;
using namespace std::chrono_literals;
using bus::Step;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop.store(true);
}

// The i-th sample of every type, the same in both processes.
bus::PoseSample pose(int i) {
  return {static_cast<std::uint32_t>(i % 7), i, i * 1e-3 + 1.0 / 3.0, -1.0 * i, std::sin(i)};
}
bus::PredictionSample prediction(int i) {
  bus::PredictionSample s{static_cast<std::uint32_t>(i % 5), i, i + 2, {}};
  for (int r = 0; r < 3 * (i % 6 + 1); ++r) s.rows.push_back(std::ldexp(1.0 + r, -(i % 40)) - r);
  return s;
}
bus::CommandSample command(int i) {
  bus::CommandSample s{static_cast<std::uint32_t>(i % 3), i + 1, {}};
  for (int r = 0; r < 9; ++r) s.inputs.push_back(std::cos(i * 9 + r));
  return s;
}
bus::ActuationSample actuation(int i) {
  return {static_cast<std::uint32_t>(i % 4), i, 0.25 * std::sin(i), -0.25 * std::cos(i),
          0.075 / (1 + i)};
}
bus::TruthSample truth(int i) {
  bus::TruthSample s{static_cast<std::uint32_t>(i % 2), i, {}, {}};
  for (int n = 0; n < 6; ++n) s.state[static_cast<size_t>(n)] = i * 10.0 + n + 0.1;
  for (int n = 0; n < 3; ++n) s.input[static_cast<size_t>(n)] = -i - 0.01 * n;
  return s;
}
bus::StatusSample status(int i) {
  return {"probe-data-" + std::to_string(i % 3),
          i,
          bus::StatusSample::State::running,
          static_cast<std::uint64_t>(i),
          static_cast<std::uint64_t>(2 * i),
          0,
          i * 1e-6,
          0.0,
          {}};
}

bool same(const bus::PoseSample& a, const bus::PoseSample& b) {
  return a.agent == b.agent && a.step == b.step && a.x == b.x && a.y == b.y && a.phi == b.phi;
}
bool same(const bus::PredictionSample& a, const bus::PredictionSample& b) {
  return a.agent == b.agent && a.step == b.step && a.first_step == b.first_step && a.rows == b.rows;
}
bool same(const bus::CommandSample& a, const bus::CommandSample& b) {
  return a.agent == b.agent && a.step == b.step && a.inputs == b.inputs;
}
bool same(const bus::ActuationSample& a, const bus::ActuationSample& b) {
  return a.agent == b.agent && a.step == b.step && a.fx == b.fx && a.fy == b.fy &&
         a.torque == b.torque;
}
bool same(const bus::TruthSample& a, const bus::TruthSample& b) {
  return a.agent == b.agent && a.step == b.step && a.state == b.state && a.input == b.input;
}
bool same(const bus::StatusSample& a, const bus::StatusSample& b) {
  return a.process == b.process && a.step == b.step && a.state == b.state &&
         a.deadline_misses == b.deadline_misses && a.late_samples == b.late_samples &&
         a.latency_s == b.latency_s;
}

// Checks one topic's samples as they arrive: each equals the expected one
// for its step, per key in increasing step order, each step once.
template <typename T>
class Checker {
 public:
  Checker(const char* name, T (*expected)(int)) : name_(name), expected_(expected) {}
  void operator()(const T& s, int step) {
    std::lock_guard<std::mutex> lock(m_);
    const std::string key = key_of(s);
    if (step < 0 || !same(s, expected_(step))) {
      error_ = std::string(name_) + ": sample for step " + std::to_string(step) +
               " differs from what was sent";
      return;
    }
    auto it = last_.find(key);
    if (it != last_.end() && step <= it->second) {
      error_ = std::string(name_) + ": step " + std::to_string(step) + " after " +
               std::to_string(it->second) + " for one key";
    }
    last_[key] = step;
    ++count_;
  }
  int count() {
    std::lock_guard<std::mutex> lock(m_);
    return count_;
  }
  std::string error() {
    std::lock_guard<std::mutex> lock(m_);
    return error_;
  }
  const char* name() const { return name_; }

 private:
  static std::string key_of(const bus::StatusSample& s) { return s.process; }
  template <typename U>
  static std::string key_of(const U& s) {
    return std::to_string(s.agent);
  }
  const char* name_;
  T (*expected_)(int);
  std::mutex m_;
  std::map<std::string, Step> last_;
  int count_ = 0;
  std::string error_;
};

struct Args {
  std::string vendor, role;
  int domain = -1, count = 200;
  double timeout_s = 30.0;
};

int usage(const char* why) {
  std::fprintf(stderr,
               "transport_probe: %s\nusage: transport_probe --vendor V --domain D --role pub|sub "
               "[--count N] [--timeout S]\n",
               why);
  return 2;
}

bool wait_until(const std::function<bool()>& done, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (g_stop.load() || std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

int timeout(const std::string& what) {
  if (g_stop.load()) {
    std::fprintf(stderr, "transport_probe: stopped by signal while waiting for %s\n", what.c_str());
    return 4;
  }
  std::fprintf(stderr, "transport_probe: timed out waiting for %s\n", what.c_str());
  return 3;
}

int run_pub(transport::DdsBus& bus, const Args& a) {
  std::atomic<bool> acked{false};
  std::atomic<bool> sub_ready{false};
  bus.subscribe(bus::Handler<bus::StatusSample>([&](const bus::StatusSample& s) {
    if (s.process == "probe-sub-done" && s.step == a.count) acked.store(true);
    if (s.process == "probe-sub-ready") sub_ready.store(true);
  }));
  for (transport::Topic t : bus::kTopics) {
    // Our own status reader (for the acknowledgement) matches our status
    // writer too: on that topic the subscriber's reader is the second.
    const int readers = t == transport::Topic::status ? 2 : 1;
    if (!wait_until([&] { return bus.matched_readers(t) >= readers; }, a.timeout_s)) {
      return timeout("a reader of " + std::string(transport::topic_name(t)) + " (domain " +
                     std::to_string(a.domain) + ")");
    }
  }
  // Our own status writer matches our status reader too: wait for a second.
  if (!wait_until([&] { return bus.matched_writers(transport::Topic::status) >= 2; },
                  a.timeout_s)) {
    return timeout("the subscriber's status writer");
  }
  // Matching is asymmetric: our writers can see the subscriber's readers
  // before those readers know our writers, and a volatile reader drops what
  // arrives meanwhile (seen between the vendors under load). So publish only
  // once the subscriber says that its readers have matched us.
  if (!wait_until([&] { return sub_ready.load(); }, a.timeout_s)) {
    return timeout("the subscriber's readers to match (its probe-sub-ready)");
  }
  for (int i = 0; i < a.count && !g_stop.load(); ++i) {
    bus.publish(pose(i));
    bus.publish(prediction(i));
    bus.publish(command(i));
    bus.publish(actuation(i));
    bus.publish(truth(i));
    bus.publish(status(i));
  }
  if (!wait_until([&] { return acked.load(); }, a.timeout_s))
    return timeout("the subscriber's acknowledgement");
  std::printf("transport_probe: published %d samples of each of 6 types; acknowledged\n", a.count);
  return 0;
}

int run_sub(transport::DdsBus& bus, const Args& a) {
  Checker<bus::PoseSample> poses("pose", pose);
  Checker<bus::PredictionSample> predictions("prediction", prediction);
  Checker<bus::CommandSample> commands("command", command);
  Checker<bus::ActuationSample> actuations("actuation", actuation);
  Checker<bus::TruthSample> truths("truth", truth);
  Checker<bus::StatusSample> statuses("status", status);
  bus.subscribe(
      bus::Handler<bus::PoseSample>([&](const auto& s) { poses(s, static_cast<int>(s.step)); }));
  bus.subscribe(bus::Handler<bus::PredictionSample>(
      [&](const auto& s) { predictions(s, static_cast<int>(s.step)); }));
  bus.subscribe(bus::Handler<bus::CommandSample>(
      [&](const auto& s) { commands(s, static_cast<int>(s.step) - 1); }));
  bus.subscribe(bus::Handler<bus::ActuationSample>(
      [&](const auto& s) { actuations(s, static_cast<int>(s.step)); }));
  bus.subscribe(
      bus::Handler<bus::TruthSample>([&](const auto& s) { truths(s, static_cast<int>(s.step)); }));
  bus.subscribe(bus::Handler<bus::StatusSample>([&](const auto& s) {
    if (s.process.rfind("probe-data-", 0) == 0) statuses(s, static_cast<int>(s.step));
  }));
  // Every reader has matched the publisher's writer (and ours): say so,
  // repeatedly, until the first sample shows that the publisher heard it.
  for (transport::Topic t : bus::kTopics) {
    if (!wait_until([&] { return bus.matched_writers(t) >= 2; }, a.timeout_s)) {
      return timeout("the publisher's writer of " + std::string(transport::topic_name(t)));
    }
  }
  const bool heard = wait_until(
      [&] {
        if (poses.count() > 0 || g_stop.load()) return true;
        bus.publish(bus::StatusSample{
            "probe-sub-ready", 0, bus::StatusSample::State::running, 0, 0, 0, 0.0, 0.0, {}});
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        return false;
      },
      a.timeout_s);
  if (!heard) return timeout("the first sample after probe-sub-ready");
  auto all = [&] {
    return poses.count() >= a.count && predictions.count() >= a.count &&
           commands.count() >= a.count && actuations.count() >= a.count &&
           truths.count() >= a.count && statuses.count() >= a.count;
  };
  const bool complete = wait_until(all, a.timeout_s);
  for (const std::string& e : {poses.error(), predictions.error(), commands.error(),
                               actuations.error(), truths.error(), statuses.error()}) {
    if (!e.empty()) {
      std::fprintf(stderr, "transport_probe: %s\n", e.c_str());
      return 1;
    }
  }
  if (!complete) {
    char what[256];
    std::snprintf(what, sizeof what,
                  "%d samples of each type; have pose %d prediction %d command %d "
                  "actuation %d truth %d status %d",
                  a.count, poses.count(), predictions.count(), commands.count(), actuations.count(),
                  truths.count(), statuses.count());
    return timeout(what);
  }
  // Acknowledge until the publisher has surely seen it (reliable, but the
  // publisher's reader may still be matching): a few times over 0.5 s.
  for (int n = 0; n < 10 && !g_stop.load(); ++n) {
    bus.publish(bus::StatusSample{"probe-sub-done",
                                  a.count,
                                  bus::StatusSample::State::stopping,
                                  0,
                                  0,
                                  bus.drops().total(),
                                  0.0,
                                  0.0,
                                  {}});
    std::this_thread::sleep_for(50ms);
  }
  std::printf(
      "transport_probe: received and checked %d samples of each of 6 types (%llu dropped)\n",
      a.count, static_cast<unsigned long long>(bus.drops().total()));
  return bus.drops().total() == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) return usage(("missing value for " + k).c_str());
    const std::string v = argv[++i];
    if (k == "--vendor")
      a.vendor = v;
    else if (k == "--role")
      a.role = v;
    else if (k == "--domain")
      a.domain = std::atoi(v.c_str());
    else if (k == "--count")
      a.count = std::atoi(v.c_str());
    else if (k == "--timeout")
      a.timeout_s = std::atof(v.c_str());
    else
      return usage(("unknown option " + k).c_str());
  }
  if (a.vendor.empty() || a.domain < 0 || (a.role != "pub" && a.role != "sub") || a.count <= 0) {
    return usage("--vendor, --domain and --role pub|sub are required");
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  transport::DdsOptions o;
  o.domain_id = a.domain;
  o.qos = transport::QosPolicy::defaults(4 * a.count);  // no sample may be overwritten unread
  o.limits.agent_count = 16;

  try {
    auto bus = transport::make_dds_bus(a.vendor, o);
    const int rc = a.role == "pub" ? run_pub(*bus, a) : run_sub(*bus, a);
    bus.reset();  // participants deleted before exit, also after a signal
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport_probe: %s\n", e.what());
    return 1;
  }
}
