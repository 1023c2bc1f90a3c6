#pragma once
// How a process of a distributed run joins it: it finds itself in the
// topology the scenario implies (runtime/topology.hpp), opens its DDS
// participant with its own vendor (launch.vendors, else transport.vendor;
// SMCPC_DDS_VENDOR overrides both), and before step 0 waits until every DDS
// endpoint it exchanges samples with has matched (never a fixed sleep), so
// that nothing it or its peers write is lost to discovery.
//
// The barrier has two phases. 1: this process's own writers and readers
// have matched every peer endpoint. That is not enough: a writer can see a
// reader matched before that reader has matched the writer, and a volatile
// reader drops what comes from a writer it does not know yet (seen between
// Fast DDS writers and Cyclone DDS readers). 2: so each process then says
// "ready" on the status topic (repeated, so a lost one does not matter) and
// waits until every process of the topology has said so; only then has
// every reader matched every writer, and steps begin.

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "smcpc/config/scenario.hpp"
#include "smcpc/runtime/clock_offset.hpp"
#include "smcpc/runtime/json_writer.hpp"
#include "smcpc/runtime/queued_bus.hpp"
#include "smcpc/runtime/topology.hpp"
#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::service {

class RunMember {
 public:
  /// Throws std::invalid_argument naming `program` when the process is not
  /// in the topology (unless `outside_topology_ok`: a device executable run
  /// on its own in realtime, for a set of boards the topology does not
  /// group) or its vendor is `inprocess`; std::runtime_error when the
  /// participant cannot be created.
  RunMember(const config::Scenario& scenario, runtime::ProcessKind kind, const std::string& name,
            const char* program, bool outside_topology_ok = false);
  ~RunMember();
  RunMember(const RunMember&) = delete;
  RunMember& operator=(const RunMember&) = delete;

  /// The bus the components use (samples handed out by drain()).
  runtime::QueuedBus& bus() { return *queued_; }
  transport::DdsBus& dds() { return *dds_; }
  const runtime::ProcessPlan& self() const { return *self_; }
  const runtime::Topology& topology() const { return topology_; }
  const std::string& vendor() const { return dds_->vendor(); }
  const config::Scenario& scenario() const { return scenario_; }

  /// The start barrier above. Logs what is still missing every
  /// launch.wait_report seconds; false when a stop signal came first.
  /// Throws std::runtime_error after launch.start_timeout, naming the topic
  /// and the counts.
  /// `idle`, when given, runs in between checks instead of a short sleep
  /// (a device process pumps its UDP link there, so that frames of peers
  /// that started earlier are taken and acknowledged).
  [[nodiscard]] bool await_peers(const std::function<void()>& idle = {});

  /// Before step 0: the start barrier (await_peers()) in lockstep, and in
  /// realtime when `wait_for_peers` (--await-peers); then, realtime, the
  /// epoch of this process's StepClock: agree_epoch() when it waited,
  /// else `given_epoch` (--epoch; empty: its own start). False on a stop
  /// signal. epoch() holds the result.
  [[nodiscard]] bool start(bool wait_for_peers, std::optional<double> given_epoch,
                           const std::function<void()>& idle = {});
  std::optional<double> epoch() const { return epoch_; }

  /// Publishes this process's status: at most every 200 ms, and always
  /// when `force` (start, end, failure).
  void report(bus::Step step, bus::StatusSample::State state, bool force = false);
  /// Counters the status carries.
  void set_deadline_misses(long n) { status_.deadline_misses = static_cast<std::uint64_t>(n); }
  void count_late_sample() { ++status_.late_samples; }
  void set_latency(double seconds) { status_.latency_s = seconds; }

  /// The clock-offset estimate (runtime/clock_offset.hpp): this process's
  /// wall clock minus the plant's, once both halves are in. The plant is the
  /// reference (none when the topology has no plant).
  std::optional<runtime::ClockOffset> clock_offset() const { return offset_; }
  /// The "clock" object of --stats: the reference, the newest estimate, its
  /// bound, the largest |offset| less its bound seen (what the offset was at
  /// least, at worst) and how many estimates there were.
  void write_clock_json(runtime::JsonWriter& json) const;
  /// "dds": the vendor, whether DDS Security is on, the samples dropped as
  /// malformed, those not sent (a topic or partition without a writer),
  /// where the vendor reports it, the participants DDS Security refused
  /// (null otherwise), and how often the start barrier made the participant
  /// anew for a stalled handshake.
  void write_dds_json(runtime::JsonWriter& json) const;

  /// Before leaving: waits (bounded) until every sample written so far is
  /// acknowledged; logs when not.
  void flush();
  /// The process has done its work and written its outputs (run_daemon
  /// calls this last): if closing the participant then hangs, the process
  /// may leave with success (see ~RunMember).
  void mark_finished() { finished_ = true; }

 private:
  std::string secure_start_hint() const;
  bool finished_ = false;
  const config::Scenario& scenario_;
  runtime::Topology topology_;
  const runtime::ProcessPlan* self_ = nullptr;
  runtime::ProcessPlan outside_;  // self_ when not in the topology
  std::unique_ptr<transport::DdsBus> dds_;
  std::unique_ptr<runtime::QueuedBus> queued_;
  bus::StatusSample status_;
  std::chrono::steady_clock::time_point last_report_{};
  int renewals_ = 0;             // participants made anew for stalled handshakes (await_peers)
  std::set<std::string> ready_;  // processes that passed phase 1 (status seen)
  double epoch_seen_ = 0.0;      // the epoch some status carried, 0 before any
  std::optional<double> epoch_;  // start()'s
  // The clock offset to the plant's (clock_offset.hpp).
  std::string reference_;          // the plant's id; empty: none
  runtime::OneWayReadings heard_;  // one-way readings of every status sender
  std::optional<runtime::ClockOffset> offset_;
  long offset_estimates_ = 0;
  double max_offset_beyond_error_s_ = 0.0;  // max(|offset| - error, 0) over the run
  bool offset_warned_ = false;              // above T/10 and not yet back below T/20
  void on_status(const bus::StatusSample& s);
  void note_offset(runtime::ClockOffset e);

  // Realtime, after await_peers(): the run's epoch (step 0) [s since
  // 1970]. `given` (--epoch) when set; else the plant chooses it 0.5 s + T
  // ahead (time for the others to hear it), unless a status already
  // carries one (a plant restarted in a run keeps the run's), and every
  // other process takes it from the statuses (bounded by
  // launch.start_timeout; a restarted process from any running peer's).
  // Every status sent afterwards carries it. Empty on a stop signal.
  std::optional<double> agree_epoch(std::optional<double> given,
                                    const std::function<void()>& idle = {});
};

}  // namespace smcpc::service
