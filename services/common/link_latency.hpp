#pragma once
// Realtime: the measured latency of each link a process receives on,
// against that link's delay budget. A sample of step j sent at its sender's
// tick is released at step j + d on this process's tick; the time between
// the two is the budget the network may use. Latency = arrival - the
// sender's tick. A sample later than its budget missed its release (late);
// one that takes more than half of it is warned about, once per link.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "smcpc/runtime/json_writer.hpp"

namespace smcpc::service {

class LinkLatency {
 public:
  /// `link`: e.g. "pose abs1 <- sensor-gateway"; `sent_unix_s`: the
  /// sender's tick [s since 1970], for the log of late samples. Returns
  /// true if late.
  bool add(const std::string& link, double latency_s, double budget_s, double sent_unix_s);
  double newest() const noexcept { return newest_; }
  long late() const noexcept { return late_; }
  /// The first kLateLog late samples of each link are kept.
  static constexpr std::size_t kLateLog = 100;
  /// "links": {link: {samples, mean_ms, max_ms, budget_ms, late, late_log:
  /// [{sent_unix_s, latency_ms}]}}.
  void write(runtime::JsonWriter& json) const;

 private:
  struct Link {
    long samples = 0;
    double sum_s = 0.0;
    double max_s = 0.0;
    double budget_s = 0.0;
    long late = 0;
    bool warned = false;
    std::vector<std::pair<double, double>> late_log;  // sent [unix s], latency [s]
  };
  std::map<std::string, Link> links_;
  double newest_ = 0.0;
  long late_ = 0;
};

}  // namespace smcpc::service
