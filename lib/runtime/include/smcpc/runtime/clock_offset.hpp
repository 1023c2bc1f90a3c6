#pragma once
// How far a process's wall clock is from the plant's, from the status
// samples both send anyway (NTP's offset estimate, with minima instead of
// one exchange).
//
// Every status carries its sender's wall clock when written (sent_s). A
// receiver's reading of a sender is arrival (on its own clock) - sent_s.
// With theta = this process's clock - the plant's, and d_in, d_out the
// one-way delays from and to the plant:
//
//   a = min over recent plant statuses here (arrival - sent_s) = d_in  + theta
//   b = min over recent statuses of ours at the plant          = d_out - theta
//
// The plant publishes its b for every process (StatusSample::
// clock_readings), so each process has both:
//
//   theta = (a - b) / 2,   |error| <= (a + b) / 2 (half the round trip)
//
// exact when the two delays are equal. The minimum over a window filters
// the queueing delay out (one sample in the window that went straight
// through is enough), and the window forgets old readings so that a clock
// that steps or drifts is followed. Pure: no clock is read here.

#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "smcpc/bus/messages.hpp"

namespace smcpc::runtime {

/// Per sender, the smallest of its last `window` one-way readings.
class OneWayReadings {
 public:
  static constexpr std::size_t kDefaultWindow = 32;  // 6.4 s of statuses at one per 200 ms
  /// Throws std::invalid_argument if window is 0.
  explicit OneWayReadings(std::size_t window = kDefaultWindow);
  /// `one_way_s`: arrival here - the sample's sent_s [s].
  void add(const std::string& sender, double one_way_s);
  std::optional<double> smallest(const std::string& sender) const;
  /// Every sender's smallest, at most `limit` of them (in name order).
  std::vector<bus::ClockReading> readings(std::size_t limit) const;

 private:
  std::size_t window_;
  std::map<std::string, std::deque<double>> recent_;
};

struct ClockOffset {
  double offset_s = 0.0;  ///< this clock - the reference's [s]
  double error_s = 0.0;   ///< bound on the estimate's error [s], >= 0
};

/// The estimate above from a = `from_reference_s`, b = `to_reference_s`.
/// a + b is the round trip and cannot be negative with real delays; if it is
/// (a clock stepped between the readings), the bound is |a + b| / 2, as
/// inconsistent as the readings, and the next readings correct it.
ClockOffset estimate_offset(double from_reference_s, double to_reference_s);

/// The reading of `process` among a status's clock_readings.
std::optional<double> reading_of(const std::vector<bus::ClockReading>& readings,
                                 const std::string& process);

}  // namespace smcpc::runtime
