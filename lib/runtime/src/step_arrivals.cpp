#include "smcpc/runtime/step_arrivals.hpp"

#include <algorithm>

namespace smcpc::runtime {

void StepArrivals::arrived(Step step) {
  newest_ = std::max(newest_, step);
  if (step <= complete_) return;
  if (step == complete_ + 1) {
    complete_ = step;
    advance();
    return;
  }
  const auto at = std::lower_bound(ahead_.begin(), ahead_.end(), step);
  if (at != ahead_.end() && *at == step) return;
  ahead_.insert(at, step);
  if (ahead_.size() > kMaxAhead) {
    ++gaps_given_up_;
    complete_ = ahead_.front() - 1;
    advance();
  }
}

// Takes in the steps waiting ahead that now follow on.
void StepArrivals::advance() {
  auto next = ahead_.begin();
  while (next != ahead_.end() && *next == complete_ + 1) {
    complete_ = *next;
    ++next;
  }
  ahead_.erase(ahead_.begin(), next);
}

}  // namespace smcpc::runtime
