#pragma once
// Realtime: the measured latency of each link a process receives on,
// against that link's delay budget. A sample of step j sent at its sender's
// tick is released at step j + d on this process's tick; the time between
// the two is the budget the network may use. Latency = arrival - the
// sender's tick. A sample later than its budget missed its release (late);
// one that takes more than half of it is warned about, once per link.

#include <map>
#include <string>

#include "smcpc/runtime/json_writer.hpp"

namespace smcpc::service {

class LinkLatency {
 public:
  /// `link`: e.g. "pose abs1 <- sensor-gateway". Returns true if late.
  bool add(const std::string& link, double latency_s, double budget_s);
  double newest() const noexcept { return newest_; }
  long late() const noexcept { return late_; }
  /// "links": {link: {samples, mean_ms, max_ms, budget_ms, late}}.
  void write(runtime::JsonWriter& json) const;

 private:
  struct Link {
    long samples = 0;
    double sum_s = 0.0;
    double max_s = 0.0;
    double budget_s = 0.0;
    long late = 0;
    bool warned = false;
  };
  std::map<std::string, Link> links_;
  double newest_ = 0.0;
  long late_ = 0;
};

}  // namespace smcpc::service
