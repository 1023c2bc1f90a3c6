#include "daemon.hpp"

#include <spdlog/spdlog.h>

#include "command_line.hpp"
#include "stop_signal.hpp"

namespace smcpc::service {

int run_daemon(RunMember& member, Daemon& daemon, const DaemonArgs& args) {
  const auto& scenario = member.scenario();
  const bool lockstep = scenario.timing.clock == config::Clock::lockstep;
  if (!member.start(args.await_peers, args.epoch, daemon.start_idle())) return kExitOk;

  StepClock clock(scenario.timing.sample_time, runtime::tick_offset(member.self().kind),
                  member.epoch(), args.seconds);
  daemon.clock_started(clock, lockstep);
  StepsRun run;
  run.reason = "the scenario ended";
  const bus::Step first = daemon.first_step(clock, lockstep);
  const bus::Step end = daemon.end_step(scenario);
  if (first > 0) spdlog::info("{}: joining the run at step {}", member.self().id, first);
  const auto started = std::chrono::steady_clock::now();
  for (bus::Step k = first; k < end; ++k) {
    const bool go = lockstep ? daemon.await(k)
                             : clock.wait_for_step(
                                   k, [&](StepClock::Clock::duration d) { daemon.take_input(d); });
    if (!go) {
      run.reason = lockstep ? stop_reason() : clock.stop_reason();
      break;
    }
    daemon.step(k);
    ++run.ran;
    run.last = k;
    // What the components did not take (the plant and the sensor gateway
    // read no topic; the statuses of the others reach every process): taken
    // here, so nothing piles up in the queue and the clock-offset estimate
    // hears every status.
    member.bus().drain();
    member.set_deadline_misses(clock.deadline_misses());
    member.report(daemon.done_after(k), bus::StatusSample::State::running);
    // Realtime, the clock bounds the run by --seconds; lockstep, this does.
    if (lockstep && args.seconds &&
        std::chrono::steady_clock::now() - started > std::chrono::duration<double>(*args.seconds)) {
      run.reason = "--seconds";
      break;
    }
  }
  daemon.before_stop(lockstep);
  member.report(run.last < 0 ? -1 : daemon.done_after(run.last), bus::StatusSample::State::stopping,
                true);
  member.flush();
  daemon.finish(run, clock, args.stats);
  member.mark_finished();
  return kExitOk;
}

}  // namespace smcpc::service
