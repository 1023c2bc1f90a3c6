#pragma once
// What the device executables (plant, actuator gateway, sensor gateway)
// share: the DDS bus they join, the realtime step clock, and the --stats
// report of their UDP link.
//
// Clock (realtime): step k is due at epoch + kT + offset. The epoch is
// --epoch (wall-clock seconds, the same for every process of a run, so their
// steps line up) or else the moment the process started its loop. Each
// process has its own offset within the period, so that what one produces
// for step k has arrived when the next consumes it on one machine:
//   plant           0      integrates period k-1, then captures y(k)
//   sensor gateway  T/2    publishes the pose of step k
//   actuator gtw.   T/4    sends the valve frame of step k (its command was
//                          computed a_i >= 1 steps earlier)
// The plant integrates period k at k+1, with the valve frame for step k
// that arrived meanwhile.

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "smcpc/config/scenario.hpp"
#include "smcpc/devices/frame_link.hpp"
#include "smcpc/runtime/bus.hpp"
#include "smcpc/runtime/json_writer.hpp"

namespace smcpc::service {

/// The scenario's DDS bus (transport.vendor, SMCPC_DDS_VENDOR overriding).
/// Throws std::invalid_argument naming `program` when the vendor is
/// `inprocess`: a separate process cannot share an in-process bus.
std::unique_ptr<runtime::Bus> device_bus(const config::Scenario& scenario, const char* program);

/// The step clock above. `run_for` bounds the whole run (--seconds).
class StepClock {
 public:
  using Clock = std::chrono::steady_clock;
  /// `epoch_s`: wall-clock [s since 1970] of step 0, or now when empty.
  StepClock(double period_s, double offset_fraction, std::optional<double> epoch_s,
            std::optional<double> run_for_s);

  /// Pumps the link (bounded waits) until step k is due. False when the run
  /// must end instead: a stop signal, or the --seconds bound.
  bool wait_for_step(runtime::Step k, devices::FrameLink& link);
  /// Why the last wait_for_step() returned false ("signal 15", "--seconds").
  const std::string& stop_reason() const { return reason_; }

 private:
  Clock::duration period_;
  Clock::time_point epoch_;
  std::optional<Clock::time_point> end_;
  std::string reason_;
};

/// Writes the link's counters as the "udp", "drops", "drops_total" and
/// "accepted" fields of the --stats object being written.
void write_link_stats(runtime::JsonWriter& json, const devices::FrameLink& link);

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
