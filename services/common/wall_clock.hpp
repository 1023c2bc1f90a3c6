#pragma once
// This process's wall clock: CLOCK_REALTIME plus the skew --clock-skew gives
// it (0 unless given). Every wall-clock reading of a daemon goes through
// here: the realtime epoch, the times its statuses carry and stamp on
// arrival, so that a skewed process behaves as one on a host whose clock is
// off by that much. The steady clock, which paces the steps, is not
// affected.

namespace smcpc::service {

/// [s since 1970]
double wall_clock_s();
/// --clock-skew: this process's wall clock reads `seconds` ahead (negative:
/// behind). Call before the run starts.
void set_clock_skew(double seconds);
double clock_skew();

}  // namespace smcpc::service
