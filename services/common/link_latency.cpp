#include "link_latency.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace smcpc::service {

bool LinkLatency::add(const std::string& link, double latency_s, double budget_s,
                      double sent_unix_s) {
  Link& l = links_[link];
  ++l.samples;
  l.sum_s += latency_s;
  l.max_s = std::max(l.max_s, latency_s);
  l.budget_s = budget_s;
  newest_ = latency_s;
  const bool late = latency_s > budget_s;
  if (late) {
    ++l.late;
    ++late_;
    if (l.late_log.size() < kLateLog) l.late_log.emplace_back(sent_unix_s, latency_s);
  }
  if (!l.warned && latency_s > 0.5 * budget_s) {
    l.warned = true;
    spdlog::warn(
        "link {}: latency {:.1f} ms takes {:.0f}% of its delay budget of {:.1f} ms{} (said once "
        "per link)",
        link, 1e3 * latency_s, 100.0 * latency_s / budget_s, 1e3 * budget_s,
        late ? ": the sample missed its release" : "");
  }
  return late;
}

void LinkLatency::write(runtime::JsonWriter& json) const {
  json.key("links").begin_object();
  for (const auto& [name, l] : links_) {
    json.key(name).begin_object();
    json.field("samples", l.samples);
    json.field("mean_ms", l.samples > 0 ? 1e3 * l.sum_s / static_cast<double>(l.samples) : 0.0);
    json.field("max_ms", 1e3 * l.max_s);
    json.field("budget_ms", 1e3 * l.budget_s);
    json.field("late", l.late);
    json.key("late_log").begin_array();
    for (const auto& [sent, latency] : l.late_log) {
      json.begin_object();
      json.field("sent_unix_s", sent);
      json.field("latency_ms", 1e3 * latency);
      json.end_object();
    }
    json.end_array();
    json.end_object();
  }
  json.end_object();
}

}  // namespace smcpc::service
