#pragma once
// Which steps of one stream (one sample type about one agent) have come in,
// for lockstep: a component may step only once every sample it could use is
// there. "The newest step that arrived" is not enough: under packet loss a
// reliable writer resends the lost sample while later ones keep coming, and
// across vendors a reader may hand the later ones out first. So this keeps
// the step up to which the stream is complete, from its first step on, and
// the few steps that came in ahead of a gap.

#include <cstddef>
#include <vector>

#include "smcpc/runtime/contract.hpp"

namespace smcpc::runtime {

class StepArrivals {
 public:
  /// Steps that may wait ahead of one gap. A gap that stays while this many
  /// later steps come in is one the writer will never fill (it has dropped
  /// the sample from its history): the stream is taken as complete past it,
  /// and counted in gaps_given_up().
  static constexpr std::size_t kMaxAhead = 1024;

  /// The stream's first step (0 unless told; a command stream starts at a_i).
  explicit StepArrivals(Step first = 0) : complete_(first - 1) {}

  /// Records that `step` came in; steps before the first, and repeats, are
  /// ignored.
  void arrived(Step step);

  /// Every step from the first to this one has come in (first - 1 before).
  Step complete_through() const noexcept { return complete_; }
  /// The largest step that came in, -1 before any.
  Step newest() const noexcept { return newest_; }
  /// Gaps skipped after kMaxAhead later steps had come in.
  long gaps_given_up() const noexcept { return gaps_given_up_; }

 private:
  void advance();

  Step complete_;
  Step newest_ = -1;
  std::vector<Step> ahead_;  // sorted, all > complete_ + 1
  long gaps_given_up_ = 0;
};

}  // namespace smcpc::runtime
