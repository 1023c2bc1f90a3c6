#pragma once
// A bus in front of another that holds back truth samples until flush(), so
// that a plant can send what the loop waits for (its pose frames) before
// what only the recorder reads. Everything else passes straight through.

#include <vector>

#include "smcpc/runtime/bus.hpp"

namespace smcpc::runtime {

class DeferredTruth final : public Bus {
 public:
  explicit DeferredTruth(Bus& inner) : inner_(inner) {}

  void publish(const PoseSample& s) override { inner_.publish(s); }
  void publish(const PredictionSample& s) override { inner_.publish(s); }
  void publish(const CommandSample& s) override { inner_.publish(s); }
  void publish(const ActuationSample& s) override { inner_.publish(s); }
  void publish(const TruthSample& s) override { held_.push_back(s); }
  void publish(const StatusSample& s) override { inner_.publish(s); }

  void subscribe(Handler<PoseSample> h) override { inner_.subscribe(std::move(h)); }
  void subscribe(Handler<PredictionSample> h) override { inner_.subscribe(std::move(h)); }
  void subscribe(Handler<CommandSample> h) override { inner_.subscribe(std::move(h)); }
  void subscribe(Handler<ActuationSample> h) override { inner_.subscribe(std::move(h)); }
  void subscribe(Handler<TruthSample> h) override { inner_.subscribe(std::move(h)); }
  void subscribe(Handler<StatusSample> h) override { inner_.subscribe(std::move(h)); }

  /// Publishes the held truth samples, in order.
  void flush() {
    for (const auto& s : held_) inner_.publish(s);
    held_.clear();
  }

 private:
  Bus& inner_;
  std::vector<TruthSample> held_;
};

}  // namespace smcpc::runtime
