#pragma once
// The in-process backend of the bus contract: publish() calls every
// subscriber of the sample's type synchronously, in subscription order, on
// the publisher's thread. No network, no threads, no copies beyond the
// handlers' own. Not thread-safe: one thread publishes and subscribes.

#include <vector>

#include "smcpc/runtime/bus.hpp"

namespace smcpc::transport {

class InProcessBus final : public runtime::Bus {
 public:
  void publish(const runtime::PoseSample& s) override { deliver(pose_, s); }
  void publish(const runtime::PredictionSample& s) override { deliver(prediction_, s); }
  void publish(const runtime::CommandSample& s) override { deliver(command_, s); }
  void publish(const runtime::ActuationSample& s) override { deliver(actuation_, s); }
  void publish(const runtime::TruthSample& s) override { deliver(truth_, s); }
  void publish(const runtime::StatusSample& s) override { deliver(status_, s); }

  void subscribe(runtime::Handler<runtime::PoseSample> h) override {
    pose_.push_back(std::move(h));
  }
  void subscribe(runtime::Handler<runtime::PredictionSample> h) override {
    prediction_.push_back(std::move(h));
  }
  void subscribe(runtime::Handler<runtime::CommandSample> h) override {
    command_.push_back(std::move(h));
  }
  void subscribe(runtime::Handler<runtime::ActuationSample> h) override {
    actuation_.push_back(std::move(h));
  }
  void subscribe(runtime::Handler<runtime::TruthSample> h) override {
    truth_.push_back(std::move(h));
  }
  void subscribe(runtime::Handler<runtime::StatusSample> h) override {
    status_.push_back(std::move(h));
  }

 private:
  template <typename T>
  static void deliver(const std::vector<runtime::Handler<T>>& handlers, const T& sample) {
    for (const auto& h : handlers) h(sample);
  }

  std::vector<runtime::Handler<runtime::PoseSample>> pose_;
  std::vector<runtime::Handler<runtime::PredictionSample>> prediction_;
  std::vector<runtime::Handler<runtime::CommandSample>> command_;
  std::vector<runtime::Handler<runtime::ActuationSample>> actuation_;
  std::vector<runtime::Handler<runtime::TruthSample>> truth_;
  std::vector<runtime::Handler<runtime::StatusSample>> status_;
};

}  // namespace smcpc::transport
