#include "smcpc/transport/dds_bus.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace smcpc::transport {

DdsBus::DdsBus(std::string vendor, DdsOptions options)
    : vendor_(std::move(vendor)), options_(std::move(options)), drops_("transport." + vendor_) {
  for (Topic t : bus::kTopics) {
    const auto& r = options_.routes[static_cast<std::size_t>(t)];
    if (!r.routed()) continue;
    if (t == Topic::status) {
      throw std::invalid_argument("transport: the status topic cannot be routed");
    }
    if (options_.watch_every_run) {
      throw std::invalid_argument("transport: a bus that watches every run has no routes");
    }
    auto& slots = writer_of_agent_[static_cast<std::size_t>(t)];
    for (const auto& partition : r.partition_of_agent) {
      const auto it = std::find(r.writes.begin(), r.writes.end(), partition);
      slots.push_back(it == r.writes.end() ? -1 : static_cast<int>(it - r.writes.begin()));
    }
  }
}

std::string_view DdsBus::dds_topic_name(Topic topic) const {
  const std::string& given = options_.topic_names[static_cast<std::size_t>(topic)];
  return given.empty() ? topic_name(topic) : std::string_view(given);
}

std::string run_partition(const std::string& run, const std::string& partition) {
  if (run.empty()) return partition;
  const std::string base = "smcpc/run/" + run;
  return partition.empty() ? base : base + "/" + partition;
}

namespace {

// A watcher's writers: a partition no run's reader reads.
constexpr const char* kWatcherPartition = "smcpc/watcher";
// A watcher's readers: every run's partitions (a DDS partition wildcard).
constexpr const char* kEveryRun = "smcpc/run/*";

std::vector<std::string> in_run(const DdsOptions& o, std::vector<std::string> partitions,
                                const char* watching) {
  for (auto& p : partitions) p = o.watch_every_run ? watching : run_partition(o.run, p);
  std::sort(partitions.begin(), partitions.end());
  partitions.erase(std::unique(partitions.begin(), partitions.end()), partitions.end());
  return partitions;
}

}  // namespace

std::vector<std::string> DdsBus::writer_partitions(Topic topic) const {
  if (!options_.writes[static_cast<std::size_t>(topic)]) return {};
  const auto& r = options_.routes[static_cast<std::size_t>(topic)];
  if (r.routed()) {
    // In writer order: writer_of_agent_ holds indices into it.
    std::vector<std::string> out;
    for (const auto& p : r.writes) out.push_back(run_partition(options_.run, p));
    return out;
  }
  return in_run(options_, {std::string()}, kWatcherPartition);
}

std::vector<std::string> DdsBus::reader_partitions(Topic topic) const {
  const auto& r = options_.routes[static_cast<std::size_t>(topic)];
  return in_run(options_, r.routed() ? r.reads : std::vector<std::string>{std::string()},
                kEveryRun);
}

void DdsBus::note_unrouted(Topic topic, std::uint32_t agent) {
  if (unrouted_.tick() != 0) {
    spdlog::error(
        "[transport.{}] not sent: a '{}' sample about agent {}, whose partition this process has "
        "no writer in ({} such samples in all)",
        vendor_, bus::topic_key(topic), agent, unrouted_.total());
  }
}

void DdsBus::note_unwritten(Topic topic) {
  if (unrouted_.tick() != 0) {
    spdlog::error(
        "[transport.{}] not sent: a '{}' sample, a topic this process does not write ({} unsent "
        "samples in all)",
        vendor_, bus::topic_key(topic), unrouted_.total());
  }
}

DdsBus::~DdsBus() = default;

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
