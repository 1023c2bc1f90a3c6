#include "smcpc/runtime/queued_bus.hpp"

#include <spdlog/spdlog.h>

#include <string_view>
#include <type_traits>
#include <utility>

namespace smcpc::runtime {
namespace {

void note_arrival(std::string_view topic, AgentId agent, Step step, StepArrivals& stream) {
  const long gaps = stream.gaps_given_up();
  const Step before = stream.complete_through();
  stream.arrived(step);
  if (stream.gaps_given_up() != gaps) {
    spdlog::warn(
        "{} of agent {}: a step after {} never came while {} later ones did; the stream is "
        "taken as complete to step {}",
        topic, agent, before, StepArrivals::kMaxAhead, stream.complete_through());
  }
}

}  // namespace

QueuedBus::QueuedBus(Bus& inner, std::size_t agents) : Implements(inner) {
  for (auto& n : arrivals_) n.assign(agents, StepArrivals{});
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
          if constexpr (bus::AgentSample<T>) {
            auto& streams = arrivals_[T::kTopic];
            if (sample.agent < streams.size())
              note_arrival(T::kKey, sample.agent, sample.step, streams[sample.agent]);
          }
          for (const auto& h : std::get<Handlers<T>>(handlers_)) h(sample);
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

Step QueuedBus::newest(Topic topic, AgentId agent) const noexcept {
  const auto& n = arrivals_[topic];
  return agent < n.size() ? n[agent].newest() : -1;
}

Step QueuedBus::complete_through(Topic topic, AgentId agent) const noexcept {
  const auto& n = arrivals_[topic];
  return agent < n.size() ? n[agent].complete_through() : -1;
}

void QueuedBus::expect_from(Topic topic, AgentId agent, Step first) {
  auto& n = arrivals_[topic];
  if (agent < n.size()) n[agent] = StepArrivals(first);
}

}  // namespace smcpc::runtime
