#include "smcpc/transport/dds_bus.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace smcpc::transport {

DdsBus::DdsBus(std::string vendor, DdsOptions options)
    : vendor_(std::move(vendor)), options_(std::move(options)), drops_("transport." + vendor_) {
  for (Topic t : kAllTopics) {
    const auto& r = options_.routes[static_cast<std::size_t>(t)];
    if (!r.routed()) continue;
    if (t == Topic::status) {
      throw std::invalid_argument("transport: the status topic cannot be routed");
    }
    auto& slots = writer_of_agent_[static_cast<std::size_t>(t)];
    for (const auto& partition : r.partition_of_agent) {
      const auto it = std::find(r.writes.begin(), r.writes.end(), partition);
      slots.push_back(it == r.writes.end() ? -1 : static_cast<int>(it - r.writes.begin()));
    }
  }
}

std::vector<std::string> DdsBus::writer_partitions(Topic topic) const {
  const auto& r = options_.routes[static_cast<std::size_t>(topic)];
  if (r.routed()) return r.writes;
  return {std::string()};
}

void DdsBus::note_unrouted(Topic topic, std::uint32_t agent) {
  if (unrouted_.tick() != 0) {
    spdlog::error(
        "[transport.{}] not sent: a '{}' sample about agent {}, whose partition this process has "
        "no writer in ({} such samples in all)",
        vendor_, topic_key(topic), agent, unrouted_.total());
  }
}

DdsBus::~DdsBus() = default;

template <typename T>
void DdsBus::add(Topic topic, Slot<T>& slot, runtime::Handler<T> h) {
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(slot.mutex);
    first = slot.handlers.empty();
    slot.handlers.push_back(std::move(h));
  }
  if (!first) return;
  try {
    open_reader(topic);
  } catch (...) {
    // No reader: forget the handler, so that a later subscribe tries again.
    std::lock_guard<std::mutex> lock(slot.mutex);
    slot.handlers.clear();
    throw;
  }
}

template <typename T>
void DdsBus::dispatch(Topic topic, Slot<T>& slot, const T& sample, std::uint32_t agent) {
  if (const auto reason = check(sample, options_.limits)) {
    drops_.count(topic, *reason, agent, sample.step);
    return;
  }
  if (!slot.window.accept(sample.step, options_.limits.step_window)) {
    drops_.count(topic, DropReason::step_out_of_window, agent, sample.step);
    return;
  }
  std::lock_guard<std::mutex> lock(slot.mutex);
  for (const auto& h : slot.handlers) h(sample);
}

void DdsBus::subscribe(runtime::Handler<runtime::PoseSample> h) {
  add(Topic::pose, pose_, std::move(h));
}
void DdsBus::subscribe(runtime::Handler<runtime::PredictionSample> h) {
  add(Topic::prediction, prediction_, std::move(h));
}
void DdsBus::subscribe(runtime::Handler<runtime::CommandSample> h) {
  add(Topic::command, command_, std::move(h));
}
void DdsBus::subscribe(runtime::Handler<runtime::ActuationSample> h) {
  add(Topic::actuation, actuation_, std::move(h));
}
void DdsBus::subscribe(runtime::Handler<runtime::TruthSample> h) {
  add(Topic::truth, truth_, std::move(h));
}
void DdsBus::subscribe(runtime::Handler<runtime::StatusSample> h) {
  add(Topic::status, status_, std::move(h));
}

void DdsBus::deliver(const runtime::PoseSample& s) {
  dispatch(Topic::pose, pose_, s, s.agent);
}
void DdsBus::deliver(const runtime::PredictionSample& s) {
  dispatch(Topic::prediction, prediction_, s, s.agent);
}
void DdsBus::deliver(const runtime::CommandSample& s) {
  dispatch(Topic::command, command_, s, s.agent);
}
void DdsBus::deliver(const runtime::ActuationSample& s) {
  dispatch(Topic::actuation, actuation_, s, s.agent);
}
void DdsBus::deliver(const runtime::TruthSample& s) {
  dispatch(Topic::truth, truth_, s, s.agent);
}
void DdsBus::deliver(const runtime::StatusSample& s) {
  dispatch(Topic::status, status_, s, 0);
}

namespace {

template <typename F>
bool poll_until(F&& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace

bool DdsBus::wait_for_readers(Topic topic, int n, std::chrono::milliseconds timeout) const {
  return poll_until([&] { return matched_readers(topic) >= n; }, timeout);
}

bool DdsBus::wait_for_writers(Topic topic, int n, std::chrono::milliseconds timeout) const {
  return poll_until([&] { return matched_writers(topic) >= n; }, timeout);
}

}  // namespace smcpc::transport
