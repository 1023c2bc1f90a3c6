// smcpc-recorder: the recorder of a distributed run. Takes the plant's truth
// samples and every process's status, shows a progress line about once a
// second (step, simulated-time factor, formation error, deadline misses),
// and when every step of every agent is in, writes DIR/trajectory.csv and
// DIR/summary.json in exactly the formats of `smcpc simulate`.

#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <map>
#include <optional>

#include "daemon_args.hpp"
#include "lockstep_wait.hpp"
#include "run_member.hpp"
#include "run_outputs.hpp"
#include "scenario_loading.hpp"
#include "stop_signal.hpp"
#include "wall_clock.hpp"

namespace {

using namespace smcpc;

constexpr const char* kProgram = "smcpc-recorder";
constexpr const char* kDescription =
    "Records the truth topic of a distributed run (transport.vendor or\n"
    "launch.vendors.recorder) and writes DIR/trajectory.csv and DIR/summary.json as\n"
    "`smcpc simulate` does, once every step of every agent has arrived. Prints a\n"
    "progress line about once a second. lockstep: waits until every peer has matched\n"
    "first (realtime: with --await-peers). realtime: stops waiting 5 s after the last\n"
    "step is due from --epoch E (with --await-peers and no --epoch: the plant's);\n"
    "--seconds S bounds the whole run.";

// The largest pairwise difference of the agents' position errors at step k
// (the formation error of metrics.hpp, x and y together).
double formation_error(const runtime::Trajectory& tr, bus::Step k) {
  double worst = 0.0;
  for (std::size_t i = 0; i < tr.agents.size(); ++i) {
    for (std::size_t j = i + 1; j < tr.agents.size(); ++j) {
      const double dx = tr.error(k, i, 0) - tr.error(k, j, 0);
      const double dy = tr.error(k, i, 1) - tr.error(k, j, 1);
      worst = std::max(worst, std::hypot(dx, dy));
    }
  }
  return worst;
}

using Clock = std::chrono::steady_clock;

// When the recorder stops waiting: realtime, 5 s after the last step is
// due; --seconds after it started; whichever comes first (none: lockstep
// without --seconds waits as long as the run goes on).
std::optional<Clock::time_point> give_up_at(const config::Scenario& scenario,
                                            std::optional<double> epoch,
                                            std::optional<double> seconds,
                                            Clock::time_point started) {
  std::optional<Clock::time_point> give_up;
  if (scenario.timing.clock == config::Clock::realtime) {
    const double wall_now = service::wall_clock_s();
    const double end =
        epoch.value_or(wall_now) +
        static_cast<double>(scenario.timing.steps() + 1) * scenario.timing.sample_time + 5.0;
    give_up = started + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(end - wall_now));
  }
  if (seconds) {
    const auto bound = started + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(*seconds));
    give_up = give_up ? std::min(*give_up, bound) : bound;
  }
  return give_up;
}

// The progress line: the newest complete step, the simulated-time factor,
// the formation error and the deadline misses every process reported.
void print_progress(const config::Scenario& scenario, const runtime::Recorder& recorder,
                    const std::map<std::string, bus::StatusSample>& status, bus::Step k,
                    Clock::time_point started) {
  std::uint64_t misses = 0;
  for (const auto& [name, s] : status) misses += s.deadline_misses;
  const double wall = std::chrono::duration<double>(Clock::now() - started).count();
  const double simulated = static_cast<double>(k + 1) * scenario.timing.sample_time;
  std::cout << fmt::format(
                   "progress step={}/{} sim_factor={:.1f} formation_error={:.3e} m "
                   "deadline_misses={}",
                   k + 1, scenario.timing.steps(), wall > 0 ? simulated / wall : 0.0,
                   formation_error(recorder.trajectory(), k), misses)
            << std::endl;
}

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return service::kExitUsage;
  if (!args.out) throw std::invalid_argument("name the output directory: --out DIR");
  if (const auto why = service::unwritable_reason(*args.out)) {
    throw std::invalid_argument("--out: " + *why);
  }
  service::RunMember member(*scenario, runtime::ProcessKind::recorder, "recorder", kProgram);
  auto log = spdlog::default_logger()->clone("recorder");
  runtime::Recorder recorder(*scenario, member.bus());
  std::map<std::string, bus::StatusSample> status;
  member.bus().subscribe(
      bus::Handler<bus::StatusSample>([&](const bus::StatusSample& s) { status[s.process] = s; }));
  const bool lockstep = scenario->timing.clock == config::Clock::lockstep;
  if (!member.start(args.await_peers, args.epoch)) return service::kExitOk;  // stopped first

  const auto started = Clock::now();
  const bus::Step steps = scenario->timing.steps();
  const auto agents = static_cast<bus::AgentId>(scenario->agents.size());
  // The newest step every agent's truth has reached.
  auto complete = [&] {
    bus::Step k = steps - 1;
    for (bus::AgentId a = 0; a < agents; ++a) {
      k = std::min(k, member.bus().newest(bus::Topic::truth, a));
    }
    return k;
  };
  const auto give_up = give_up_at(*scenario, member.epoch(), args.seconds, started);

  std::string reason = "the scenario ended";
  auto next_progress = started + std::chrono::seconds(1);
  bus::Step shown = -1;
  auto progress = [&](bus::Step k) {
    if (k < 0) return;
    print_progress(*scenario, recorder, status, k, started);
    shown = k;
  };
  std::optional<Clock::time_point> first_at;
  for (;;) {
    member.bus().wait_for_arrival(std::chrono::milliseconds(50));
    member.bus().drain();
    const bus::Step k = complete();
    if (!first_at && k >= 0) {
      first_at = Clock::now();
      const double unix_now = service::wall_clock_s();
      log->info("step 0 recorded at unix={:.6f}", unix_now);
    }
    if (k == steps - 1) break;
    const auto now = Clock::now();
    if (now >= next_progress) {
      progress(k);
      next_progress = now + std::chrono::seconds(1);
    }
    if (service::stop_requested()) {
      reason = service::stop_reason();
      break;
    }
    if (give_up && now >= *give_up) {
      reason = lockstep ? "--seconds" : "the last step was due 5 s ago";
      break;
    }
    member.report(k, bus::StatusSample::State::running);
  }
  if (shown != complete()) progress(complete());
  member.report(complete(), bus::StatusSample::State::stopping, true);
  const std::size_t missing = recorder.missing_rows();
  service::write_run_outputs(*args.out, scenario->name, recorder.trajectory(), &std::cout);
  if (missing > 0) {
    log->error("stopped ({}) with {} of {} rows missing; wrote what arrived to {}", reason, missing,
               recorder.trajectory().rows.size(), *args.out);
    return service::kExitFailed;
  }
  const double run_s =
      first_at ? std::chrono::duration<double>(Clock::now() - *first_at).count() : 0.0;
  log->info(
      "every row recorded ({} steps, {} agents) in {:.3f} s from step 0 (sim_factor={:.1f}): wrote "
      "{}/trajectory.csv and summary.json",
      steps, agents, run_s,
      run_s > 0 ? static_cast<double>(steps) * scenario->timing.sample_time / run_s : 0.0,
      *args.out);
  return service::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return service::daemon_main(
      argc, argv, kProgram, kDescription,
      {"--out", "--set", "--seconds", "--epoch", "--await-peers", "--clock-skew"}, run);
}
