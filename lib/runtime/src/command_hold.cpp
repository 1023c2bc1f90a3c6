#include "smcpc/runtime/command_hold.hpp"

#include <algorithm>
#include <utility>

namespace smcpc::runtime {

CommandArrival CommandHold::push(const CommandSample& c, Step release) {
  if (held_ && c.step < held_->step) return CommandArrival::stale;
  release = std::max(release, c.step);
  // One waiting for the same step is replaced: the later arrival wins.
  const auto same = std::find_if(pending_.begin(), pending_.end(),
                                 [&](const Pending& p) { return p.command.step == c.step; });
  const bool duplicate = same != pending_.end() || (held_ && held_->step == c.step);
  if (same != pending_.end()) pending_.erase(same);
  // After every one released at or before `release` (arrival order). For
  // the held step it waits like any other and replaces the held one at the
  // next release.
  const auto at = std::upper_bound(pending_.begin(), pending_.end(), release,
                                   [](Step r, const Pending& p) { return r < p.release; });
  pending_.insert(at, Pending{release, c});
  return duplicate ? CommandArrival::duplicate : CommandArrival::queued;
}

std::array<double, 3> CommandHold::input(Step k) {
  while (!pending_.empty() && pending_.front().release <= k) {
    // Extra delays let a newer command overtake an older one: never go back.
    if (!held_ || pending_.front().command.step >= held_->step) {
      held_ = std::move(pending_.front().command);
    }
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
