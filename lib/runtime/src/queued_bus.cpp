#include "smcpc/runtime/queued_bus.hpp"

#include <tuple>
#include <utility>

namespace smcpc::runtime {
namespace {

template <typename T>
constexpr SampleKind kind_of() {
  if constexpr (std::is_same_v<T, PoseSample>) return SampleKind::pose;
  if constexpr (std::is_same_v<T, PredictionSample>) return SampleKind::prediction;
  if constexpr (std::is_same_v<T, CommandSample>) return SampleKind::command;
  if constexpr (std::is_same_v<T, ActuationSample>) return SampleKind::actuation;
  if constexpr (std::is_same_v<T, TruthSample>) return SampleKind::truth;
  return SampleKind::status;
}

}  // namespace

const char* sample_kind_name(SampleKind kind) noexcept {
  static constexpr const char* kNames[] = {"pose",      "prediction", "command",
                                           "actuation", "truth",      "status"};
  return kNames[static_cast<std::size_t>(kind)];
}

QueuedBus::QueuedBus(Bus& inner, std::size_t agents) : ForwardingBus(inner) {
  for (auto& n : newest_) n.assign(agents, -1);
}

template <typename T>
void QueuedBus::add(Handler<T> h) {
  auto& list = std::get<std::vector<Handler<T>>>(handlers_);
  if (list.empty()) {
    inner().subscribe(Handler<T>([this](const T& s) { enqueue(Sample(s)); }));
  }
  list.push_back(std::move(h));
}

void QueuedBus::subscribe(Handler<PoseSample> h) {
  add(std::move(h));
}
void QueuedBus::subscribe(Handler<PredictionSample> h) {
  add(std::move(h));
}
void QueuedBus::subscribe(Handler<CommandSample> h) {
  add(std::move(h));
}
void QueuedBus::subscribe(Handler<ActuationSample> h) {
  add(std::move(h));
}
void QueuedBus::subscribe(Handler<TruthSample> h) {
  add(std::move(h));
}
void QueuedBus::subscribe(Handler<StatusSample> h) {
  add(std::move(h));
}

void QueuedBus::enqueue(Sample s) {
  const auto now = std::chrono::steady_clock::now();
  {
    const std::lock_guard lock(mutex_);
    queue_.emplace_back(std::move(s), now);
  }
  arrived_.notify_all();
}

std::size_t QueuedBus::drain() {
  taken_.clear();
  {
    const std::lock_guard lock(mutex_);
    std::swap(taken_, queue_);
    woken_ = false;
  }
  for (const auto& [s, at] : taken_) {
    arrival_ = at;
    std::visit(
        [this](const auto& sample) {
          using T = std::decay_t<decltype(sample)>;
          if constexpr (!std::is_same_v<T, StatusSample>) {
            auto& newest = newest_[static_cast<std::size_t>(kind_of<T>())];
            if (sample.agent < newest.size() && newest[sample.agent] < sample.step) {
              newest[sample.agent] = sample.step;
            }
          }
          for (const auto& h : std::get<std::vector<Handler<T>>>(handlers_)) h(sample);
        },
        s);
  }
  return taken_.size();
}

bool QueuedBus::wait_for_arrival(std::chrono::nanoseconds timeout) {
  std::unique_lock lock(mutex_);
  return arrived_.wait_for(lock, timeout, [this] { return !queue_.empty() || woken_; });
}

void QueuedBus::wake() {
  {
    const std::lock_guard lock(mutex_);
    woken_ = true;
  }
  arrived_.notify_all();
}

Step QueuedBus::newest(SampleKind kind, AgentId agent) const noexcept {
  const auto& n = newest_[static_cast<std::size_t>(kind)];
  return agent < n.size() ? n[agent] : -1;
}

}  // namespace smcpc::runtime
