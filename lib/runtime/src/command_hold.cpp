#include "smcpc/runtime/command_hold.hpp"

#include <algorithm>
#include <utility>

namespace smcpc::runtime {

CommandArrival CommandHold::push(const CommandSample& c) {
  if (held_ && c.step < held_->step) return CommandArrival::stale;
  // The first waiting command not before c's step.
  auto it = std::lower_bound(pending_.begin(), pending_.end(), c.step,
                             [](const CommandSample& p, Step s) { return p.step < s; });
  if (it != pending_.end() && it->step == c.step) {
    *it = c;
    return CommandArrival::duplicate;
  }
  const bool duplicate = held_ && held_->step == c.step;
  // For the held step it waits like any other and replaces the held one at
  // the next release: the later arrival wins.
  pending_.insert(it, c);
  return duplicate ? CommandArrival::duplicate : CommandArrival::queued;
}

std::array<double, 3> CommandHold::input(Step k) {
  while (!pending_.empty() && pending_.front().step <= k) {
    held_ = std::move(pending_.front());
    pending_.pop_front();
  }
  std::array<double, 3> u{0.0, 0.0, 0.0};
  if (!held_) return u;
  const auto elements = static_cast<Step>(held_->inputs.size() / 3);
  if (elements == 0) return u;
  const auto e = static_cast<std::size_t>(std::clamp<Step>(k - held_->step, 0, elements - 1));
  u = {held_->inputs[3 * e], held_->inputs[3 * e + 1], held_->inputs[3 * e + 2]};
  return u;
}

}  // namespace smcpc::runtime
