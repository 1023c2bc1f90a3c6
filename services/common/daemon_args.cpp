#include "daemon_args.hpp"

#include "arg_walker.hpp"
#include "stop_signal.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

namespace smcpc::service {

namespace {

// Bounded so that every time derived from it fits the clocks' integer
// nanoseconds (about 292 years).
double positive_seconds(const std::string& flag, const std::string& text, double max) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v) || v <= 0.0 || v > max)
    throw UsageError{flag + " needs a number of seconds in (0, " + std::to_string(max) +
                     "], not '" + text + "'"};
  return v;
}

DaemonArgs parse(int argc, char** argv, const std::vector<std::string>& allowed) {
  DaemonArgs a;
  const auto takes = [&](const std::string& flag) {
    return flag == "--config" || std::find(allowed.begin(), allowed.end(), flag) != allowed.end();
  };
  ArgWalker w(argc, argv, 1);
  while (w.next()) {
    const std::string& arg = w.arg();
    if (arg == "--help" || arg == "-h") {
      a.help = true;
    } else if (arg.rfind("-", 0) != 0) {
      throw UsageError{"unexpected argument '" + arg +
                       "' (the scenario is given as --config FILE)"};
    } else if (!takes(arg)) {
      throw UsageError{"unknown option '" + arg + "'"};
    } else if (arg == "--config") {
      if (!a.config.empty()) throw UsageError{"--config given twice"};
      a.config = w.value();
    } else if (arg == "--set") {
      a.overrides.push_back(w.value());
    } else if (arg == "--agent") {
      const std::string name = w.value();
      if (std::find(a.agents.begin(), a.agents.end(), name) != a.agents.end())
        throw UsageError{"--agent " + name + " given twice"};
      a.agents.push_back(name);
    } else if (arg == "--await-peers") {
      a.await_peers = true;
    } else if (arg == "--node") {
      if (a.node) throw UsageError{"--node given twice"};
      a.node = w.value();
    } else if (arg == "--gateway") {
      if (a.gateway) throw UsageError{"--gateway given twice"};
      a.gateway = w.value();
    } else if (arg == "--out") {
      a.out = w.value();
    } else if (arg == "--stats") {
      a.stats = w.value();
    } else if (arg == "--seconds") {
      a.seconds = positive_seconds(arg, w.value(), 1e7);
    } else if (arg == "--epoch") {
      a.epoch = positive_seconds(arg, w.value(), 4e9);  // before the year 2096
    }
  }
  if (!a.help && a.config.empty()) throw UsageError{"missing --config FILE"};
  return a;
}

}  // namespace

ParsedDaemonArgs parse_daemon_args(int argc, char** argv, const char* program, const char* usage,
                                   const std::vector<std::string>& allowed) {
  ParsedDaemonArgs p;
  try {
    p.args = parse(argc, argv, allowed);
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.message << "\n" << usage;
    p.exit_code = 2;
    return p;
  }
  if (p.args.help) {
    std::cout << usage;
    p.exit_code = 0;
  }
  return p;
}

int daemon_main(int argc, char** argv, const char* program, const char* usage,
                const std::vector<std::string>& allowed,
                const std::function<int(const DaemonArgs&)>& run) {
  const auto parsed = parse_daemon_args(argc, argv, program, usage, allowed);
  if (parsed.exit_code >= 0) return parsed.exit_code;
  install_stop_handlers();
  try {
    return run(parsed.args);
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace smcpc::service
