#include "daemon_args.hpp"

#include <algorithm>
#include <iostream>
#include <stdexcept>

#include "command_line.hpp"
#include "stop_signal.hpp"
#include "wall_clock.hpp"

namespace smcpc::service {

namespace {

// Every flag a daemon may take, declared once; each program adds those it
// lists in `allowed`.
void declare(CLI::App& app, DaemonArgs& a, const std::vector<std::string>& allowed) {
  const auto takes = [&](const std::string& flag) {
    return std::find(allowed.begin(), allowed.end(), flag) != allowed.end();
  };
  // An optional<T> member, set when the flag is given.
  const auto into = [](auto& field) { return [&field](const auto& v) { field = v; }; };
  app.add_option("--config", a.config, "the scenario file")->required()->type_name("FILE");
  if (takes("--set")) {
    app.add_option("--set", a.overrides, "override a scenario key (repeatable, in order)")
        ->type_name("KEY=VALUE")
        ->expected(1)
        ->take_all();
  }
  if (takes("--agent")) {
    app.add_option("--agent", a.agents,
                   "an agent whose valve board this process drives (repeatable)")
        ->type_name("NAME")
        ->expected(1)
        ->take_all();
  }
  if (takes("--gateway")) {
    app.add_option_function<std::string>(
           "--gateway", into(a.gateway),
           "the devices.actuator_gateways entry whose agents this process drives")
        ->type_name("NAME");
  }
  if (takes("--node")) {
    app.add_option_function<std::string>("--node", into(a.node),
                                         "the cloud (clouds[].name) this node hosts")
        ->type_name("CLOUD");
  }
  if (takes("--out")) {
    app.add_option_function<std::string>("--out", into(a.out), "the output directory")
        ->type_name("DIR");
  }
  if (takes("--stats")) {
    app.add_option_function<std::string>("--stats", into(a.stats),
                                         "write counters as JSON here at exit")
        ->type_name("FILE");
  }
  if (takes("--seconds")) {
    app.add_option_function<double>("--seconds", into(a.seconds),
                                    "stop after this many wall-clock seconds")
        ->check(seconds_up_to(1e7))
        ->type_name("S");
  }
  if (takes("--epoch")) {
    app.add_option_function<double>(
           "--epoch", into(a.epoch),
           "realtime: step 0 starts at E [s since 1970, UTC], shared by every process of "
           "the run (default: the plant's, with --await-peers; else this process's start)")
        ->check(seconds_up_to(4e9))  // before the year 2096
        ->type_name("E");
  }
  if (takes("--clock-skew")) {
    app.add_option_function<double>(
           "--clock-skew", into(a.clock_skew),
           "pretend this host's wall clock is S seconds ahead (negative: behind), to rehearse a "
           "deployment whose clocks are not in sync")
        ->check(CLI::Range(-3600.0, 3600.0))
        ->type_name("S");
  }
  if (takes("--await-peers")) {
    app.add_flag("--await-peers", a.await_peers,
                 "realtime: wait until every peer of the run has matched before step 0, then take "
                 "the run's epoch (lockstep always waits)");
  }
}

}  // namespace

ParsedDaemonArgs parse_daemon_args(int argc, char** argv, const char* program,
                                   const char* description,
                                   const std::vector<std::string>& allowed) {
  ParsedDaemonArgs p;
  CLI::App app(description, program);
  declare(app, p.args, allowed);
  add_common_options(app, p.log);
  p.exit_code = parse_command_line(app, argc, argv);
  if (p.exit_code >= 0) return p;
  auto& agents = p.args.agents;
  for (auto it = agents.begin(); it != agents.end(); ++it) {
    if (std::find(it + 1, agents.end(), *it) != agents.end()) {
      std::cerr << program << ": --agent " << *it << " given twice\n";
      p.exit_code = kExitUsage;
      return p;
    }
  }
  return p;
}

int daemon_main(int argc, char** argv, const char* program, const char* description,
                const std::vector<std::string>& allowed,
                const std::function<int(const DaemonArgs&)>& run) {
  try {
    const auto parsed = parse_daemon_args(argc, argv, program, description, allowed);
    if (parsed.exit_code >= 0) return parsed.exit_code;
    apply_log_options(parsed.log, program);
    if (parsed.args.clock_skew) set_clock_skew(*parsed.args.clock_skew);
    install_stop_handlers();
    return run(parsed.args);
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << '\n';
    return kExitFailed;
  }
}

}  // namespace smcpc::service
