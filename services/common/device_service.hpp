#pragma once
// What the device executables (plant, actuator gateway, sensor gateway)
// share: the realtime step clock, the lockstep links, and the --stats
// report of their UDP link.
//
// Clock (realtime): step k is due at epoch + kT + offset. The epoch is
// --epoch (wall-clock seconds, the same for every process of a run, so their
// steps line up) or else the moment the process started its loop. Each kind
// of process has its own offset within the period, runtime::tick_offset()
// (topology.hpp), so that what one produces for step k has arrived when the
// next consumes it on one machine.

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "smcpc/bus/bus.hpp"
#include "smcpc/config/scenario.hpp"
#include "smcpc/devices/frame_link.hpp"
#include "smcpc/runtime/json_writer.hpp"
#include "smcpc/runtime/queued_bus.hpp"

namespace smcpc::service {

/// The step clock above. `run_for` bounds the whole run (--seconds).
class StepClock {
 public:
  using Clock = std::chrono::steady_clock;
  /// `epoch_s`: wall-clock [s since 1970] of step 0, or now when empty.
  StepClock(double period_s, double offset_fraction, std::optional<double> epoch_s,
            std::optional<double> run_for_s);

  /// The step a process joining now starts from: 0 before the epoch, else
  /// the next one due (a process restarted in the middle of a run does not
  /// replay the steps it missed).
  bus::Step first_step() const;
  /// Pumps the link (bounded waits) until step k is due. False when the run
  /// must end instead: a stop signal, or the --seconds bound.
  [[nodiscard]] bool wait_for_step(bus::Step k, devices::FrameLink& link);
  /// The same, draining the bus while it waits (a daemon without a link).
  [[nodiscard]] bool wait_for_step(bus::Step k, runtime::QueuedBus& bus);
  /// The same over any input: `wait(d)` waits for input at most d (0: takes
  /// what is queued).
  [[nodiscard]] bool wait_for_step(bus::Step k, const std::function<void(Clock::duration)>& wait);
  /// When step k begins at offset fraction `offset` of the period (another
  /// process's tick of step k), on this clock.
  Clock::time_point tick(bus::Step k, double offset) const {
    return base_ + period_ * k + std::chrono::duration_cast<Clock::duration>(period_ * offset);
  }
  Clock::duration period() const { return period_; }
  /// A time point of this clock as wall-clock time [s since 1970].
  double unix_time(Clock::time_point t) const {
    return unix_at_base_s_ + std::chrono::duration<double>(t - base_).count();
  }
  /// Steps that began more than T/2 after they were due.
  long deadline_misses() const { return misses_; }
  /// One deadline miss: when its step was due [s since 1970] and how late
  /// it began.
  struct Miss {
    bus::Step step = 0;
    double due_unix_s = 0.0;
    double late_ms = 0.0;
  };
  /// The first kMissLog misses (the count goes on beyond them).
  static constexpr std::size_t kMissLog = 100;
  const std::vector<Miss>& misses() const { return miss_log_; }
  /// The latest start of any step after it was due [ms].
  double max_start_late_ms() const { return max_late_ms_; }
  /// Writes "deadline_misses", "max_start_late_ms" and "deadline_miss_log"
  /// (each miss's step, due_unix_s and late_ms) into a --stats object.
  void write_json(runtime::JsonWriter& json) const;
  /// Why the last wait_for_step() returned false ("signal 15", "--seconds").
  const std::string& stop_reason() const { return reason_; }

 private:
  Clock::duration period_;
  Clock::time_point base_;   // step 0 at offset 0
  Clock::time_point epoch_;  // step 0 at this clock's offset
  std::optional<Clock::time_point> end_;
  std::string reason_;
  long misses_ = 0;
  double max_late_ms_ = 0.0;
  double unix_at_base_s_ = 0.0;  // the wall clock at base_, for the miss log
  std::vector<Miss> miss_log_;
};

/// How often a lockstep link resends an unacknowledged frame before it
/// calls it lost: for a whole minute of resend_timeout periods, since in
/// lockstep a lost frame stops the run (the receiver's wait says so).
int max_resends(const config::Scenario& scenario);

/// Before a process leaves: in lockstep, pumps the link until every frame it
/// sent is acknowledged (a warning names what is left), so that the last
/// step reaches its receiver, then lingers (FrameLink::linger) until the
/// peer is quiet for ten resend timeouts, so that a peer whose ack was lost
/// gets it; 5 s at most in all. In realtime takes what is queued.
void settle_link(devices::FrameLink& link, bool lockstep);

/// Writes the link's counters as the "udp", "drops", "drops_total" and
/// "accepted" fields of the --stats object being written.
void write_link_stats(runtime::JsonWriter& json, const devices::FrameLink& link);

/// A --stats report: one JSON object with "program", "steps", "stopped_by"
/// and what `extra` adds, written through a temporary file and a rename so
/// a reader never sees half of it.
void write_json_stats(const std::string& path, const char* program, long steps,
                      const std::string& stopped_by,
                      const std::function<void(runtime::JsonWriter&)>& extra);

/// The --stats report, when asked for: one JSON object with "program",
/// "steps", "stopped_by", the link's counters (write_link_stats) and what
/// `extra` adds, written to `path` through a temporary file and a rename so
/// a reader never sees half of it.
void write_stats(const std::optional<std::string>& path, const char* program, long steps,
                 const std::string& stopped_by, const devices::FrameLink& link,
                 const std::function<void(runtime::JsonWriter&)>& extra);

/// The UDP endpoint of a configured address (throws std::invalid_argument).
devices::Ipv4Endpoint endpoint(const config::UdpEndpoint& e);

}  // namespace smcpc::service
