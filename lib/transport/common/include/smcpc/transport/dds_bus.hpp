#pragma once
// What every DDS backend shares, above the vendor: the handler registry, the
// validation of incoming samples (dropped and counted, never delivered), and
// the options. A backend only creates its entities, translates samples
// between these domain types and its generated wire types, and calls
// deliver() from its delivery thread.

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

#include "smcpc/runtime/bus.hpp"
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

struct DdsOptions {
  Delivery delivery = Delivery::listener;
  int domain_id = 0;  ///< 0..232
  QosPolicy qos = QosPolicy::defaults();
  SampleLimits limits;
  /// Confine discovery and traffic to loopback with the shipped config/dds
  /// files, unless the user set CYCLONEDDS_URI / FASTRTPS_DEFAULT_PROFILES_FILE.
  bool loopback_only = true;
};

class DdsBus : public runtime::Bus {
 public:
  DdsBus(std::string vendor, DdsOptions options);
  ~DdsBus() override;

  void publish(const runtime::PoseSample& s) override { write(s); }
  void publish(const runtime::PredictionSample& s) override { write(s); }
  void publish(const runtime::CommandSample& s) override { write(s); }
  void publish(const runtime::ActuationSample& s) override { write(s); }
  void publish(const runtime::TruthSample& s) override { write(s); }
  void publish(const runtime::StatusSample& s) override { write(s); }

  void subscribe(runtime::Handler<runtime::PoseSample> h) override;
  void subscribe(runtime::Handler<runtime::PredictionSample> h) override;
  void subscribe(runtime::Handler<runtime::CommandSample> h) override;
  void subscribe(runtime::Handler<runtime::ActuationSample> h) override;
  void subscribe(runtime::Handler<runtime::TruthSample> h) override;
  void subscribe(runtime::Handler<runtime::StatusSample> h) override;

  /// Readers matched by this bus's writer of `topic`, its own reader included.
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

 protected:
  virtual void write(const runtime::PoseSample& s) = 0;
  virtual void write(const runtime::PredictionSample& s) = 0;
  virtual void write(const runtime::CommandSample& s) = 0;
  virtual void write(const runtime::ActuationSample& s) = 0;
  virtual void write(const runtime::TruthSample& s) = 0;
  virtual void write(const runtime::StatusSample& s) = 0;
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
  template <typename T>
  void add(Topic topic, Slot<T>& slot, runtime::Handler<T> h);
  template <typename T>
  void dispatch(Topic topic, Slot<T>& slot, const T& sample, std::uint32_t agent);

  std::string vendor_;
  DdsOptions options_;
  DropCounters drops_;
  Slot<runtime::PoseSample> pose_;
  Slot<runtime::PredictionSample> prediction_;
  Slot<runtime::CommandSample> command_;
  Slot<runtime::ActuationSample> actuation_;
  Slot<runtime::TruthSample> truth_;
  Slot<runtime::StatusSample> status_;
};

}  // namespace smcpc::transport
