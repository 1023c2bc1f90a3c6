#pragma once
// Seeded network impairments (network.impairments, docs/network.md): whether
// a sample is lost and how many steps it is late, decided at the receiver.
//
// Every decision is a pure function of (seed, flow, sender, receiver, sample
// step, entry): a counter-based hash, not a shared generator. So `simulate`
// and every launched process reach the same decisions without sharing any
// state, in any order of arrival, and the same seed always gives the same
// run. An entry with burst > 1 is a two-state Gilbert-Elliott chain per link
// whose state at step j follows from the draws of steps 0..j of that link;
// the chain's states are kept as they are computed (one bit per step).
//
// A sample of step j on a link of fixed delay D with extra delay e can be
// used from step j + D + e; a lost one never. A link with no matching entry
// is perfect: never lost, never late, and nothing is computed for it.

#include <cstdint>
#include <optional>
#include <vector>

#include "smcpc/config/scenario.hpp"
#include "smcpc/runtime/contract.hpp"

namespace smcpc::runtime {

/// What the network does to one sample.
struct Delivery {
  bool lost = false;
  int extra = 0;  ///< steps added to the link's fixed delay
};

/// The draw behind every decision: uniform in [0, 1), a pure function of
/// its arguments (`purpose` separates the loss draw from the delay draw).
double impairment_draw(std::uint64_t seed, config::Flow flow, int sender, int receiver, Step step,
                       int entry, int purpose) noexcept;

/// One receiving link: flow, sender and receiver fixed.
class LinkImpairment {
 public:
  LinkImpairment() = default;  ///< a perfect link
  /// The entries of scenario.network.impairments that match (flow, sender,
  /// receiver), agents by index in scenario.agents.
  LinkImpairment(const config::Scenario& scenario, config::Flow flow, int sender, int receiver);

  /// The decision for the sample of `step` (steps before 0: delivered, on time).
  Delivery at(Step step);
  /// No entry matches: every sample arrives on time.
  bool perfect() const noexcept { return rules_.empty(); }
  /// The largest extra delay any sample can get [steps].
  int max_extra() const noexcept { return max_extra_; }
  /// The smallest extra delay every sample gets [steps].
  int min_extra() const noexcept { return min_extra_; }
  /// Whether any entry can lose a sample.
  bool lossy() const noexcept;

  /// The newest sample step j in (after, k - delay] that is not lost and is
  /// usable by step k (j + delay + extra <= k), if any. Calls for one link
  /// should come with k non-decreasing (a lockstep schedule); then each call
  /// costs O(max_extra).
  std::optional<Step> newest_usable(Step k, int delay, Step after);

 private:
  struct Rule {
    int entry = 0;
    double loss = 0.0;
    double burst = 1.0;
    int lo = 0;
    int hi = 0;
    std::vector<bool> bad;  // Gilbert-Elliott state per step (burst > 1 only)
  };
  bool lost(Rule& rule, Step step);

  std::uint64_t seed_ = 0;
  config::Flow flow_ = config::Flow::any;
  int sender_ = 0;
  int receiver_ = 0;
  std::vector<Rule> rules_;
  int max_extra_ = 0;
  int min_extra_ = 0;
  // newest_usable's memory: every step below settled_to_ is known, and the
  // newest of them that is not lost is settled_newest_ (-1: none).
  Step settled_to_ = 0;
  Step settled_newest_ = -1;
};

}  // namespace smcpc::runtime
