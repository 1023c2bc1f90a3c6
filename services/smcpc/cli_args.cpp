#include "cli_args.hpp"

#include <algorithm>
#include <iostream>

namespace smcpc::cli {

Args parse_args(int argc, char** argv, int first, const std::vector<std::string>& allowed) {
  Args a;
  auto takes = [&](const std::string& flag) {
    return std::find(allowed.begin(), allowed.end(), flag) != allowed.end();
  };
  service::ArgWalker w(argc, argv, first);
  while (w.next()) {
    const std::string& arg = w.arg();
    if (arg == "--help" || arg == "-h") {
      a.help = true;
    } else if (arg.rfind("--", 0) == 0 && !takes(arg)) {
      throw UsageError{"unknown option '" + arg + "'"};
    } else if (arg == "--set") {
      a.overrides.push_back(w.value());
    } else if (arg == "--out") {
      a.out = w.value();
    } else if (arg == "--vendor") {
      a.vendor = w.value();
    } else if (arg == "--host") {
      a.host = w.value();
    } else if (arg == "--allow-unstable") {
      a.allow_unstable = true;
    } else if (arg == "--json") {
      a.json = true;
    } else if (arg == "--matrices") {
      a.matrices = true;
    } else if (a.config.empty()) {
      a.config = arg;
    } else {
      throw UsageError{"unexpected argument '" + arg + "' (the scenario file is '" + a.config +
                       "')"};
    }
  }
  if (!a.help && a.config.empty()) throw UsageError{"missing the scenario file CONFIG"};
  return a;
}

Parsed parse_subcommand(int argc, char** argv, const char* name, const char* usage,
                        const std::vector<std::string>& allowed, bool require_out) {
  Parsed p;
  try {
    p.args = parse_args(argc, argv, 2, allowed);
    if (require_out && !p.args.help && !p.args.out) throw UsageError{"missing --out DIR"};
  } catch (const UsageError& e) {
    std::cerr << "smcpc " << name << ": " << e.message << "\n" << usage;
    p.exit_code = 2;
    return p;
  }
  if (p.args.help) {
    std::cout << usage;
    p.exit_code = 0;
  }
  return p;
}

}  // namespace smcpc::cli
