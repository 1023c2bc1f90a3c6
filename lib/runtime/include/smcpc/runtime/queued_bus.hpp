#pragma once
// A bus for a process that steps its components on one thread while samples
// arrive on the middleware's threads: publish() goes straight to the inner
// bus; what arrives is queued, and drain() hands it to the subscribed
// handlers on the caller's thread, in arrival order. So the components need
// no locks, and a handler never runs while a component steps.
//
// It also keeps, per sample type and agent, the newest step drained: in
// lockstep a component waits until every sample it may release at step k is
// there (see lockstep_wait.hpp). Samples of one publisher arrive in order
// (reliable, ordered per publisher), so "newest >= k" means "k has arrived".

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <variant>
#include <vector>

#include "smcpc/runtime/forwarding_bus.hpp"

namespace smcpc::runtime {

enum class SampleKind : std::uint8_t { pose, prediction, command, actuation, truth, status };
inline constexpr std::size_t kSampleKinds = 6;
/// "pose", "prediction", ... (the topic keys of the configuration).
const char* sample_kind_name(SampleKind kind) noexcept;

class QueuedBus final : public ForwardingBus {
 public:
  /// `agents`: how many agents the scenario has (newest() tracks those).
  /// Publishing goes straight to `inner` (ForwardingBus).
  QueuedBus(Bus& inner, std::size_t agents);

  void subscribe(Handler<PoseSample> h) override;
  void subscribe(Handler<PredictionSample> h) override;
  void subscribe(Handler<CommandSample> h) override;
  void subscribe(Handler<ActuationSample> h) override;
  void subscribe(Handler<TruthSample> h) override;
  void subscribe(Handler<StatusSample> h) override;

  /// Runs the handlers of everything queued so far; returns how many samples.
  std::size_t drain();
  /// Blocks until something is queued or `timeout` passed; true if queued.
  bool wait_for_arrival(std::chrono::nanoseconds timeout);
  /// Wakes a wait_for_arrival() (a stop request, for instance).
  void wake();

  /// During drain(): when the sample being handed out arrived (its
  /// middleware delivered it), for measuring link latency.
  std::chrono::steady_clock::time_point arrival_time() const noexcept { return arrival_; }

  /// The newest step drained of `kind` about `agent`; -1 before any (and
  /// for agents beyond the scenario's, or status samples).
  Step newest(SampleKind kind, AgentId agent) const noexcept;

 private:
  using Sample = std::variant<PoseSample, PredictionSample, CommandSample, ActuationSample,
                              TruthSample, StatusSample>;
  template <typename T>
  void add(Handler<T> h);
  void enqueue(Sample s);

  std::mutex mutex_;
  std::condition_variable arrived_;
  using Arrival = std::pair<Sample, std::chrono::steady_clock::time_point>;
  std::vector<Arrival> queue_;
  std::vector<Arrival> taken_;  // drained batch; reused
  std::chrono::steady_clock::time_point arrival_{};
  bool woken_ = false;
  std::tuple<std::vector<Handler<PoseSample>>, std::vector<Handler<PredictionSample>>,
             std::vector<Handler<CommandSample>>, std::vector<Handler<ActuationSample>>,
             std::vector<Handler<TruthSample>>, std::vector<Handler<StatusSample>>>
      handlers_;
  std::array<std::vector<Step>, kSampleKinds> newest_;
};

}  // namespace smcpc::runtime
