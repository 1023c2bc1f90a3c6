#include "smcpc/transport/sample_checks.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

namespace smcpc::transport {
namespace {

bool finite(double v) {
  return std::isfinite(v);
}

template <typename Range>
bool all_finite(const Range& r) {
  for (double v : r) {
    if (!finite(v)) return false;
  }
  return true;
}

bool known(std::uint32_t agent, const SampleLimits& l) {
  return l.agent_count == 0 || agent < l.agent_count;
}

bool triples(std::size_t n, std::size_t max) {
  return n > 0 && n % 3 == 0 && n <= max;
}

}  // namespace

std::string_view drop_reason_name(DropReason r) {
  switch (r) {
    case DropReason::non_finite:
      return "non-finite value";
    case DropReason::unknown_agent:
      return "unknown agent";
    case DropReason::bad_length:
      return "sequence of the wrong length";
    case DropReason::step_out_of_window:
      return "step outside the expected window";
  }
  return "unknown";
}

bool StepWindow::accept(bus::Step step, bus::Step window) {
  if (!any_.load(std::memory_order_acquire)) {
    newest_.store(step, std::memory_order_relaxed);
    any_.store(true, std::memory_order_release);
    return true;
  }
  bus::Step newest = newest_.load(std::memory_order_relaxed);
  if (step > newest + window || step < newest - window) return false;
  while (step > newest && !newest_.compare_exchange_weak(newest, step, std::memory_order_relaxed)) {
  }
  return true;
}

std::optional<DropReason> check(const bus::PoseSample& s, const SampleLimits& l) {
  if (!known(s.agent, l)) return DropReason::unknown_agent;
  if (!finite(s.x) || !finite(s.y) || !finite(s.phi)) return DropReason::non_finite;
  return std::nullopt;
}

std::optional<DropReason> check(const bus::PredictionSample& s, const SampleLimits& l) {
  if (!known(s.agent, l)) return DropReason::unknown_agent;
  if (!triples(s.rows.size(), l.max_rows)) return DropReason::bad_length;
  if (!all_finite(s.rows)) return DropReason::non_finite;
  return std::nullopt;
}

std::optional<DropReason> check(const bus::CommandSample& s, const SampleLimits& l) {
  if (!known(s.agent, l)) return DropReason::unknown_agent;
  if (!triples(s.inputs.size(), l.max_inputs)) return DropReason::bad_length;
  if (!all_finite(s.inputs)) return DropReason::non_finite;
  return std::nullopt;
}

std::optional<DropReason> check(const bus::ActuationSample& s, const SampleLimits& l) {
  if (!known(s.agent, l)) return DropReason::unknown_agent;
  if (!finite(s.fx) || !finite(s.fy) || !finite(s.torque)) return DropReason::non_finite;
  return std::nullopt;
}

std::optional<DropReason> check(const bus::TruthSample& s, const SampleLimits& l) {
  if (!known(s.agent, l)) return DropReason::unknown_agent;
  if (!all_finite(s.state) || !all_finite(s.input)) return DropReason::non_finite;
  return std::nullopt;
}

std::optional<DropReason> check(const bus::StatusSample& s, const SampleLimits&) {
  if (s.process.empty() || s.process.size() > 128 || s.run.size() > 64)
    return DropReason::bad_length;
  if (s.clock_readings.size() > bus::StatusSample::kMaxClockReadings) return DropReason::bad_length;
  for (const auto& r : s.clock_readings) {
    if (r.process.empty() || r.process.size() > 128) return DropReason::bad_length;
    if (!finite(r.one_way_s)) return DropReason::non_finite;
  }
  if (!finite(s.latency_s) || !finite(s.epoch_s) || !finite(s.sent_s) ||
      !finite(s.clock_offset_s) || !finite(s.clock_offset_error_s))
    return DropReason::non_finite;
  return std::nullopt;
}

void DropCounters::count(Topic topic, DropReason reason, std::uint32_t agent, bus::Step step) {
  Cell& c = cells_[static_cast<size_t>(topic)][static_cast<size_t>(reason)];
  const std::uint64_t n = c.count.fetch_add(1, std::memory_order_relaxed) + 1;
  const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::steady_clock::now().time_since_epoch())
                       .count();
  std::int64_t last = c.last_log_ns.load(std::memory_order_relaxed);
  if (last != 0 && now - last < 1'000'000'000) return;
  if (!c.last_log_ns.compare_exchange_strong(last, now, std::memory_order_relaxed)) return;
  const std::uint64_t since = n - c.logged.exchange(n, std::memory_order_relaxed);
  auto log = spdlog::get(logger_);
  if (!log) log = spdlog::default_logger();
  log->warn("dropped {} sample(s) on topic='{}' reason='{}' (latest agent={} step={}; {} in all)",
            since, topic_key(topic), drop_reason_name(reason), agent, step, n);
}

std::uint64_t DropCounters::get(Topic topic, DropReason reason) const {
  return cells_[static_cast<size_t>(topic)][static_cast<size_t>(reason)].count.load(
      std::memory_order_relaxed);
}

std::uint64_t DropCounters::total() const {
  std::uint64_t n = 0;
  for (const auto& row : cells_) {
    for (const auto& c : row) n += c.count.load(std::memory_order_relaxed);
  }
  return n;
}

}  // namespace smcpc::transport
