#include "run_member.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "command_line.hpp"
#include "dds_options.hpp"
#include "secure_files.hpp"
#include "smcpc/transport/factory.hpp"
#include "stop_signal.hpp"
#include "wall_clock.hpp"

namespace smcpc::service {
namespace {

// How long a handshake may stay open before the start barrier gives this
// process a new participant. Fast DDS ends a good one within a second here
// (eight Release processes on two cores); the rest is margin for a loaded
// machine, and the barrier looks at most this often.
constexpr std::chrono::seconds kHandshakeStall{10};

// The process's DDS partitions (runtime/topology.hpp) as the bus's routes.
transport::Routes routes_of(const runtime::Topology& t, const runtime::ProcessPlan& p) {
  transport::Routes routes{};
  for (std::size_t k = 0; k < bus::kTopicCount; ++k) {
    if (!runtime::routed(static_cast<bus::Topic>(k))) continue;
    auto& r = routes[k];
    r.partition_of_agent = t.agent_partition;
    r.writes = p.partitions[k].writes;
    r.reads = p.partitions[k].reads;
  }
  return routes;
}

}  // namespace

RunMember::RunMember(const config::Scenario& scenario, runtime::ProcessKind kind,
                     const std::string& name, const char* program, bool outside_topology_ok)
    : scenario_(scenario), topology_(runtime::plan_topology(scenario)) {
  self_ = topology_.find(kind, name);
  if (self_ == nullptr && outside_topology_ok) {
    outside_.kind = kind;
    outside_.name = name;
    outside_.id = std::string(runtime::process_kind_name(kind)) + "/" + name;
    outside_.vendor = scenario.transport.vendor;
    outside_.writes = {bus::Topic::status};
    // Boards the topology does not group: read every partition of what a
    // gateway reads, and keep what is for these boards.
    const auto every = runtime::every_partition(topology_);
    for (std::size_t k = 0; k < bus::kTopicCount; ++k) {
      if (runtime::routed(static_cast<bus::Topic>(k))) outside_.partitions[k].reads = every;
    }
    self_ = &outside_;
  }
  if (self_ == nullptr) {
    std::string known;
    for (const auto& p : topology_.processes) {
      if (p.kind == kind) known += (known.empty() ? "" : ", ") + p.name;
    }
    throw std::invalid_argument(std::string(program) + ": " + scenario.source + " has no " +
                                runtime::process_kind_name(kind) + " named '" + name +
                                "' (it has: " + known + ")");
  }
  const std::string vendor = transport::resolve_vendor(self_->vendor);
  if (vendor == "inprocess") {
    throw std::invalid_argument(std::string(program) +
                                " talks to the other processes over DDS: set transport.vendor " +
                                "(or launch.vendors." + self_->name + ") in " + scenario.source +
                                " to fastdds or cyclonedds, or SMCPC_DDS_VENDOR");
  }
  auto options = dds_options(scenario);
  options.routes = routes_of(topology_, *self_);
  options.writes = {};
  for (const bus::Topic t : self_->writes) options.writes[bus::index(t)] = true;
  apply_security(scenario, self_->id, options);
  dds_ = transport::make_dds_bus(vendor, options);
  queued_ = std::make_unique<runtime::QueuedBus>(*dds_, scenario.agents.size());
  status_.process = self_->id;
  status_.run = scenario.transport.run_id;
  for (const auto& p : topology_.processes) {
    if (p.kind == runtime::ProcessKind::plant) reference_ = p.id;
  }
  queued_->subscribe(
      bus::Handler<bus::StatusSample>([this](const bus::StatusSample& s) { on_status(s); }));
}

void RunMember::on_status(const bus::StatusSample& s) {
  if (s.state != bus::StatusSample::State::starting) ready_.insert(s.process);
  if (s.epoch_s > 0.0) epoch_seen_ = s.epoch_s;
  if (s.process == self_->id || s.sent_s <= 0.0) return;
  // Only the run's own processes: the readings are kept per sender, and a
  // peer making up names must not grow them (nor crowd the plant's
  // clock_readings).
  const auto& procs = topology_.processes;
  if (std::none_of(procs.begin(), procs.end(), [&](const auto& p) { return p.id == s.process; })) {
    return;
  }
  // When it arrived (the middleware's thread stamped it), on this wall clock.
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - queued_->arrival_time())
          .count();
  heard_.add(s.process, wall_clock_s() - waited - s.sent_s);
  if (s.process != reference_) return;
  const auto from_plant = heard_.smallest(reference_);
  const auto at_plant = runtime::reading_of(s.clock_readings, self_->id);
  if (from_plant && at_plant) note_offset(runtime::estimate_offset(*from_plant, *at_plant));
}

void RunMember::note_offset(runtime::ClockOffset e) {
  offset_ = e;
  ++offset_estimates_;
  max_offset_beyond_error_s_ =
      std::max(max_offset_beyond_error_s_, std::abs(e.offset_s) - e.error_s);
  status_.clock_offset_s = e.offset_s;
  status_.clock_offset_error_s = e.error_s;
  // Only realtime steps by the wall clock; lockstep does not care.
  if (scenario_.timing.clock != config::Clock::realtime) return;
  const double limit = scenario_.timing.sample_time / 10.0;
  // Only an offset that is above the limit even at the near end of its
  // bound: the first estimates of a run, from one reading each way taken
  // while the processes start, can be tens of ms out (and say so).
  if (!offset_warned_ && std::abs(e.offset_s) - e.error_s > limit) {
    offset_warned_ = true;
    spdlog::warn(
        "{}: the clock of host '{}' is {:+.1f} ms off the plant's ({:.1f} ms), more than T/10 = "
        "{:.1f} ms: its realtime steps are that far from the others'; synchronise the hosts' "
        "clocks (chrony or PTP, docs/deployment.md)",
        self_->id, self_->host, e.offset_s * 1e3, e.error_s * 1e3, limit * 1e3);
  } else if (offset_warned_ && std::abs(e.offset_s) < limit / 2.0) {
    offset_warned_ = false;
    spdlog::info("{}: the clock of host '{}' is back within {:.1f} ms of the plant's ({:+.1f} ms)",
                 self_->id, self_->host, limit / 2.0 * 1e3, e.offset_s * 1e3);
  }
}

void RunMember::write_clock_json(runtime::JsonWriter& json) const {
  json.key("clock").begin_object();
  json.field("reference", reference_);
  json.field("skew_s", clock_skew());
  if (self_->id == reference_) {
    json.field("is_reference", true);
    json.field("processes_heard",
               static_cast<long>(heard_.readings(bus::StatusSample::kMaxClockReadings).size()));
  } else if (offset_) {
    json.field("offset_ms", offset_->offset_s * 1e3);
    json.field("error_ms", offset_->error_s * 1e3);
    json.field("max_offset_beyond_error_ms", max_offset_beyond_error_s_ * 1e3);
  } else {
    json.key("offset_ms").null();
  }
  json.field("estimates", offset_estimates_);
  json.end_object();
}

// Under DDS Security a peer that never appears is most often one that
// cannot authenticate: another vendor (whose handshake with this one fails
// for some pairs of participants), or files of another security directory.
std::string RunMember::secure_start_hint() const {
  if (!dds_->options().security) return "";
  return " (under transport.security: is every process on " + dds_->vendor() +
         ", and do all use the same `smcpc security init` directory? "
         "docs/security.md#mixed-vendors)";
}

void RunMember::write_dds_json(runtime::JsonWriter& json) const {
  json.key("dds").begin_object();
  json.field("vendor", dds_->vendor());
  json.field("secure", dds_->options().security.has_value());
  json.field("dropped_samples", static_cast<long long>(dds_->drops().total()));
  json.field("unsent", static_cast<long long>(dds_->unrouted()));
  if (const auto rejected = dds_->rejected_participants()) {
    json.field("rejected_participants", static_cast<long long>(*rejected));
  } else {
    json.key("rejected_participants").null();
  }
  json.field("participant_renewals", static_cast<long long>(renewals_));
  json.end_object();
}

// The participant first: its delivery threads call into the queue.
//
// Fast DDS 2.9 can hang while it deletes a writer (its heartbeat thread
// spins on the history; fixed upstream after 2.9), seen in mixed-vendor runs
// after every output was written. A process is not to outlive its run for
// that: a close that takes longer than kCloseLimit is abandoned with a
// warning, and the process exits at once, with success if it had finished
// its work (mark_finished()), else with failure.
RunMember::~RunMember() {
  constexpr auto kCloseLimit = std::chrono::seconds(2);
  std::mutex mutex;
  std::condition_variable closed;
  bool done = false;
  std::thread watchdog([&] {
    std::unique_lock lock(mutex);
    if (closed.wait_for(lock, kCloseLimit, [&] { return done; })) return;
    spdlog::warn(
        "{}: closing the DDS participant took longer than {} s (a known Fast DDS 2.9 "
        "shutdown hang); leaving without it",
        self_->id, kCloseLimit.count());
    spdlog::default_logger()->flush();
    std::_Exit(finished_ ? kExitOk : kExitFailed);
  });
  dds_.reset();
  {
    const std::lock_guard lock(mutex);
    done = true;
  }
  closed.notify_all();
  watchdog.join();
}

bool RunMember::await_peers(const std::function<void()>& idle) {
  using Clock = std::chrono::steady_clock;
  if (self_ == &outside_) {
    throw std::invalid_argument(self_->id + " is not a process of the topology of " +
                                scenario_.source + ", so it has no peers to wait for");
  }
  const auto expected = runtime::expected_matches(topology_, *self_);
  const auto start = Clock::now();
  auto next_report = start + std::chrono::duration<double>(scenario_.launch.wait_report);
  const auto deadline = start + std::chrono::duration<double>(scenario_.launch.start_timeout);
  auto renewed = start;  // the last look for stalled handshakes
  for (;;) {
    std::string missing;
    for (const auto& e : expected) {
      const auto t = e.topic;
      const int have = e.readers ? dds_->matched_readers(t) : dds_->matched_writers(t);
      if (have < e.count) {
        missing +=
            fmt::format("{}{} {} of {} matched ({} of {})", missing.empty() ? "" : "; ",
                        e.readers ? "readers" : "writers", have, bus::topic_key(e.topic), e.count,
                        e.readers ? "the readers in the topology" : "every process");
      }
    }
    if (missing.empty()) break;
    if (stop_requested()) return false;
    const auto now = Clock::now();
    if (now >= deadline) {
      throw std::runtime_error(fmt::format(
          "{}: the other processes of the run did not all appear within launch.start_timeout = {} "
          "s: {}{}",
          self_->id, scenario_.launch.start_timeout, missing, secure_start_hint()));
    }
    if (now >= next_report) {
      spdlog::warn("{}: waiting for the other processes of the run: {}", self_->id, missing);
      next_report = now + std::chrono::duration<double>(scenario_.launch.wait_report);
    }
    if (now - renewed >= kHandshakeStall) {
      // A handshake of Fast DDS 2.9 that stalls stays stalled: only a new
      // participant (a new GUID) starts it over, with every peer.
      if (const int stalled = dds_->stalled_handshakes(kHandshakeStall); stalled > 0) {
        if (dds_->renew_participant()) {
          ++renewals_;
          spdlog::warn(
              "{}: DDS Security: the handshake with {} participant(s) has not ended in {} s; "
              "made this process's participant anew ({} in all; docs/security.md#fast-dds)",
              self_->id, stalled, kHandshakeStall.count(), renewals_);
        }
      }
      renewed = now;
    }
    report(-1, bus::StatusSample::State::starting);
    if (idle) {
      idle();
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  // Phase 2: everyone's "ready".
  ready_.insert(self_->id);
  for (;;) {
    queued_->drain();
    std::string missing;
    for (const auto& p : topology_.processes) {
      if (ready_.count(p.id) == 0) missing += (missing.empty() ? "" : ", ") + p.id;
    }
    if (missing.empty()) break;
    if (stop_requested()) return false;
    const auto now = Clock::now();
    if (now >= deadline) {
      throw std::runtime_error(fmt::format(
          "{}: not every process of the run was ready within launch.start_timeout = {} s: {}{}",
          self_->id, scenario_.launch.start_timeout, missing, secure_start_hint()));
    }
    if (now >= next_report) {
      spdlog::warn("{}: matched; waiting for the others to be ready: {}", self_->id, missing);
      next_report = now + std::chrono::duration<double>(scenario_.launch.wait_report);
    }
    if (now - last_report_ >= std::chrono::milliseconds(20)) {
      report(-1, bus::StatusSample::State::running, true);
    }
    if (idle) {
      idle();
    } else {
      queued_->wait_for_arrival(std::chrono::milliseconds(2));
    }
  }
  // Once more, for a peer that missed the last one while it was matching.
  report(-1, bus::StatusSample::State::running, true);
  spdlog::info("{}: every peer matched and ready after {:.3f} s (over {})", self_->id,
               std::chrono::duration<double>(Clock::now() - start).count(), dds_->vendor());
  return true;
}

bool RunMember::start(bool wait_for_peers, std::optional<double> given_epoch,
                      const std::function<void()>& idle) {
  const bool lockstep = scenario_.timing.clock == config::Clock::lockstep;
  epoch_ = given_epoch;
  if (!lockstep && !wait_for_peers) return true;
  if (!await_peers(idle)) return false;
  if (lockstep) return true;
  epoch_ = agree_epoch(given_epoch, idle);
  return epoch_.has_value();
}

std::optional<double> RunMember::agree_epoch(std::optional<double> given,
                                             const std::function<void()>& idle) {
  using Clock = std::chrono::steady_clock;
  queued_->drain();
  if (given) {
    status_.epoch_s = *given;
  } else if (self_->kind == runtime::ProcessKind::plant) {
    const double now = wall_clock_s();
    status_.epoch_s = epoch_seen_ > 0.0 ? epoch_seen_ : now + 0.5 + scenario_.timing.sample_time;
    spdlog::info("{}: {} the run's epoch {:.6f} ({:.3f} s from now)", self_->id,
                 epoch_seen_ > 0.0 ? "keeps" : "chose", status_.epoch_s, status_.epoch_s - now);
  } else {
    const auto start = Clock::now();
    auto next_report = start + std::chrono::duration<double>(scenario_.launch.wait_report);
    const auto deadline = start + std::chrono::duration<double>(scenario_.launch.start_timeout);
    while (epoch_seen_ <= 0.0) {
      if (stop_requested()) return std::nullopt;
      const auto now = Clock::now();
      if (now >= deadline) {
        throw std::runtime_error(fmt::format(
            "{}: no epoch from the plant within launch.start_timeout = {} s (give --epoch, or "
            "start the plant with --await-peers)",
            self_->id, scenario_.launch.start_timeout));
      }
      if (now >= next_report) {
        spdlog::warn("{}: waiting for the run's epoch from the plant", self_->id);
        next_report = now + std::chrono::duration<double>(scenario_.launch.wait_report);
      }
      if (idle) {
        idle();
      } else {
        queued_->wait_for_arrival(std::chrono::milliseconds(2));
      }
      queued_->drain();
    }
    status_.epoch_s = epoch_seen_;
  }
  report(-1, bus::StatusSample::State::running, true);
  return status_.epoch_s;
}

void RunMember::report(bus::Step step, bus::StatusSample::State state, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_report_ < std::chrono::milliseconds(200)) return;
  last_report_ = now;
  status_.step = step;
  status_.state = state;
  status_.dropped_samples = dds_->drops().total();
  if (self_->id == reference_) {
    status_.clock_readings = heard_.readings(bus::StatusSample::kMaxClockReadings);
  }
  status_.sent_s = wall_clock_s();
  dds_->publish(status_);
}

void RunMember::flush() {
  // A reader of another vendor whose process has already left can stay
  // matched for a while without acknowledging: bounded, and not an error
  // (the consumers of the last samples, the recorder first, check that
  // they have them).
  if (!dds_->flush(std::chrono::seconds(1))) {
    spdlog::info("{}: not every sample was acknowledged within 1 s of the end", self_->id);
  }
}

}  // namespace smcpc::service
