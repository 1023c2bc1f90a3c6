#pragma once
// Command-line arguments of the long-running executables (plant, gateways,
// cloud-node daemon, recorder): `--config FILE` plus what each takes, every
// flag declared once (daemon_args.cpp) and --help generated from them.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "command_line.hpp"

namespace smcpc::service {

struct DaemonArgs {
  std::string config;                  ///< --config FILE (required)
  std::vector<std::string> overrides;  ///< --set key=value, in order
  std::vector<std::string> agents;     ///< --agent NAME, repeatable
  std::optional<std::string> node;     ///< --node NAME: the cloud a cloud-node daemon hosts
  std::optional<std::string> gateway;  ///< --gateway NAME: devices.actuator_gateways entry
  std::optional<std::string> out;      ///< --out DIR: where the recorder writes
  std::optional<std::string> stats;    ///< --stats FILE: counters as JSON at exit
  std::optional<double> seconds;       ///< --seconds S: stop after S wall seconds
  /// --epoch E: step 0 starts at E [s since 1970, UTC, CLOCK_REALTIME], shared
  /// by every process of a run; default: agreed with the peers when
  /// --await-peers (RunMember::agree_epoch), else at start.
  std::optional<double> epoch;
  /// --await-peers: in realtime too, wait until every peer of the run has
  /// matched before step 0 (lockstep always does), then agree on the epoch.
  bool await_peers = false;
  /// --clock-skew S: this process's wall clock reads S seconds ahead
  /// (negative: behind), as on a host whose clock is off: for rehearsing a
  /// badly synchronised deployment (wall_clock.hpp).
  std::optional<double> clock_skew;
};

/// The arguments, or the exit code to return now: 0 after printing --help or
/// --version, 2 after a usage error (command_line.hpp). `allowed` lists the
/// flags this program takes besides --config and the common ones;
/// `description` heads its --help.
struct ParsedDaemonArgs {
  DaemonArgs args;
  LogOptions log;
  int exit_code = -1;  ///< >= 0: return it
};
ParsedDaemonArgs parse_daemon_args(int argc, char** argv, const char* program,
                                   const char* description,
                                   const std::vector<std::string>& allowed);

/// The whole main() of a daemon: parses the arguments (--help, usage
/// errors), sends the logs to stderr at --log-level, installs the stop
/// handlers, calls `run`, and turns an exception into "PROGRAM: error: ..."
/// and exit code 1 (command_line.hpp has the exit-code rule).
int daemon_main(int argc, char** argv, const char* program, const char* description,
                const std::vector<std::string>& allowed,
                const std::function<int(const DaemonArgs&)>& run);

}  // namespace smcpc::service
