#pragma once
// A bus for a process that steps its components on one thread while samples
// arrive on the middleware's threads: publish() goes straight to the inner
// bus; what arrives is queued, and drain() hands it to the subscribed
// handlers on the caller's thread, in arrival order. So the components need
// no locks, and a handler never runs while a component steps.
//
// It also keeps, per sample type and agent, which steps were drained
// (step_arrivals.hpp): in lockstep a component waits until every sample it
// may release at step k is there (see lockstep_wait.hpp). Under loss a
// later sample can come in before an earlier one that was resent, so the
// wait asks for the step up to which a stream is complete, not its newest.

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "smcpc/runtime/contract.hpp"
#include "smcpc/runtime/step_arrivals.hpp"

namespace smcpc::runtime {

class QueuedBus final : public bus::Implements<QueuedBus, ForwardingBus> {
 public:
  /// `agents`: how many agents the scenario has (newest() and
  /// complete_through() track those).
  /// Publishing goes straight to `inner` (ForwardingBus).
  QueuedBus(Bus& inner, std::size_t agents);

  template <typename T>
  void publish_sample(const T& s) {
    inner().publish(s);
  }
  /// The handler runs in drain(), on the caller's thread.
  template <typename T>
  void subscribe_sample(Handler<T> h);

  /// Runs the handlers of everything queued so far; returns how many samples.
  std::size_t drain();
  /// Blocks until something is queued or `timeout` passed; true if queued.
  bool wait_for_arrival(std::chrono::nanoseconds timeout);
  /// Wakes a wait_for_arrival() (a stop request, for instance).
  void wake();

  /// During drain(): when the sample being handed out arrived (its
  /// middleware delivered it), for measuring link latency.
  std::chrono::steady_clock::time_point arrival_time() const noexcept { return arrival_; }

  /// The newest step drained of `topic` about `agent`; -1 before any (and
  /// for agents beyond the scenario's, or status samples).
  Step newest(Topic topic, AgentId agent) const noexcept;
  /// Every step of `topic` about `agent` from the stream's first one (see
  /// expect_from()) to this one has been drained; first - 1 before.
  Step complete_through(Topic topic, AgentId agent) const noexcept;
  /// The first step `agent`'s stream of `topic` will have (0 unless told:
  /// commands start at a_i). Call before anything of it arrives.
  void expect_from(Topic topic, AgentId agent, Step first);

 private:
  using Sample = bus::ForEachSample<std::variant>;
  template <typename T>
  using Handlers = std::vector<Handler<T>>;
  void enqueue(Sample s);

  std::mutex mutex_;
  std::condition_variable arrived_;
  using Arrival = std::pair<Sample, std::chrono::steady_clock::time_point>;
  std::vector<Arrival> queue_;
  std::vector<Arrival> taken_;  // drained batch; reused
  std::chrono::steady_clock::time_point arrival_{};
  bool woken_ = false;
  bus::PerSampleTuple<Handlers> handlers_;
  bus::PerTopic<std::vector<StepArrivals>> arrivals_;
};

template <typename T>
void QueuedBus::subscribe_sample(Handler<T> h) {
  auto& list = std::get<Handlers<T>>(handlers_);
  if (list.empty()) {
    inner().subscribe(Handler<T>([this](const T& s) { enqueue(Sample(s)); }));
  }
  list.push_back(std::move(h));
}

}  // namespace smcpc::runtime
