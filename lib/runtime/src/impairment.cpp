#include "smcpc/runtime/impairment.hpp"

#include <algorithm>
#include <cmath>

namespace smcpc::runtime {
namespace {

// SplitMix64's finaliser: a bijection that spreads every input bit.
std::uint64_t mix(std::uint64_t z) noexcept {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31U);
}

bool names(const std::vector<std::string>& list, const std::string& name) {
  return list.empty() || std::find(list.begin(), list.end(), name) != list.end();
}

enum Purpose : int { kLossDraw = 0, kDelayDraw = 1 };

}  // namespace

double impairment_draw(std::uint64_t seed, config::Flow flow, int sender, int receiver, Step step,
                       int entry, int purpose) noexcept {
  std::uint64_t h = mix(seed);
  for (const auto word : {static_cast<std::uint64_t>(flow), static_cast<std::uint64_t>(sender),
                          static_cast<std::uint64_t>(receiver), static_cast<std::uint64_t>(step),
                          static_cast<std::uint64_t>(entry), static_cast<std::uint64_t>(purpose)}) {
    h = mix(h ^ word);
  }
  return static_cast<double>(h >> 11U) * 0x1.0p-53;
}

LinkImpairment::LinkImpairment(const config::Scenario& sc, config::Flow flow, int sender,
                               int receiver)
    : seed_(sc.network.seed), flow_(flow), sender_(sender), receiver_(receiver) {
  const auto& from = sc.agents.at(static_cast<std::size_t>(sender)).name;
  const auto& to = sc.agents.at(static_cast<std::size_t>(receiver)).name;
  const auto& entries = sc.network.impairments;
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const auto& c = entries[e];
    if (c.flow != config::Flow::any && c.flow != flow) continue;
    if (!names(c.from, from) || !names(c.to, to)) continue;
    if (c.loss <= 0.0 && c.extra_delay[1] == 0) continue;  // does nothing
    Rule r;
    r.entry = static_cast<int>(e);
    r.loss = c.loss;
    r.burst = c.burst;
    r.lo = c.extra_delay[0];
    r.hi = c.extra_delay[1];
    max_extra_ += r.hi;
    min_extra_ += r.lo;
    rules_.push_back(std::move(r));
  }
}

bool LinkImpairment::lossy() const noexcept {
  return std::any_of(rules_.begin(), rules_.end(), [](const Rule& r) { return r.loss > 0.0; });
}

bool LinkImpairment::lost(Rule& r, Step step) {
  if (r.loss <= 0.0) return false;
  if (r.loss >= 1.0) return true;
  auto draw = [&](Step j) {
    return impairment_draw(seed_, flow_, sender_, receiver_, j, r.entry, kLossDraw);
  };
  if (r.burst <= 1.0) return draw(step) < r.loss;  // independent
  // Gilbert-Elliott: lost runs last `burst` steps on average (leave the bad
  // state with 1 / burst), and the long-run share of bad steps is `loss`
  // (enter it with loss / (burst (1 - loss))); step 0 starts in the
  // stationary distribution.
  const double leave = 1.0 / r.burst;
  const double enter = r.loss / (r.burst * (1.0 - r.loss));
  while (static_cast<Step>(r.bad.size()) <= step) {
    const auto j = static_cast<Step>(r.bad.size());
    const double u = draw(j);
    const bool bad = j == 0 ? u < r.loss : (r.bad.back() ? u >= leave : u < enter);
    r.bad.push_back(bad);
  }
  return r.bad[static_cast<std::size_t>(step)];
}

Delivery LinkImpairment::at(Step step) {
  Delivery d;
  if (step < 0) return d;
  for (Rule& r : rules_) {
    if (lost(r, step)) d.lost = true;
    if (r.hi > r.lo) {
      const double u = impairment_draw(seed_, flow_, sender_, receiver_, step, r.entry, kDelayDraw);
      const auto span = static_cast<double>(r.hi - r.lo + 1);
      d.extra += r.lo + std::min(r.hi - r.lo, static_cast<int>(std::floor(u * span)));
    } else {
      d.extra += r.lo;
    }
  }
  return d;
}

std::optional<Step> LinkImpairment::newest_usable(Step k, int delay, Step after) {
  const Step top = k - delay;
  if (top < 0 || top <= after) return std::nullopt;
  if (rules_.empty()) return top;
  // Steps up to top - max_extra are usable by k unless lost: settle them once.
  const Step settled_top = top - max_extra_;
  if (settled_to_ > settled_top + 1) {  // k went back: start over
    settled_to_ = 0;
    settled_newest_ = -1;
  }
  for (; settled_to_ <= settled_top; ++settled_to_) {
    if (!at(settled_to_).lost) settled_newest_ = settled_to_;
  }
  for (Step j = top; j > std::max(settled_top, after); --j) {
    const Delivery d = at(j);
    if (!d.lost && j + delay + d.extra <= k) return j;
  }
  if (settled_newest_ > after) return settled_newest_;
  return std::nullopt;
}

}  // namespace smcpc::runtime
