#pragma once
// The `smcpc` command line: every subcommand and flag declared once
// (cli_args.cpp, CLI11), so that `smcpc help`, `smcpc CMD --help` and the
// parsing cannot drift apart.

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "command_line.hpp"

namespace smcpc::cli {

struct Args {
  std::string config;                  ///< the scenario file
  std::vector<std::string> overrides;  ///< --set key=value, in order
  std::optional<std::string> out;      ///< --out DIR
  std::optional<std::string> vendor;   ///< --vendor V (launch)
  std::optional<std::string> host;     ///< --host H (launch)
  std::optional<double> clock_skew;    ///< --clock-skew S (launch)
  bool allow_unstable = false;         ///< --allow-unstable
  bool json = false;                   ///< --json
  bool matrices = false;               ///< --matrices
  service::LogOptions log;             ///< --log-level, --quiet
};

/// The subcommands, each with its options bound to `args`.
struct Commands {
  CLI::App* simulate = nullptr;
  CLI::App* launch = nullptr;
  CLI::App* explain = nullptr;
  CLI::App* schema = nullptr;
  CLI::App* security = nullptr;       ///< `smcpc security`, which needs a subcommand:
  CLI::App* security_init = nullptr;  ///< `smcpc security init`
  CLI::App* help = nullptr;
};
Commands declare_commands(CLI::App& app, Args& args);

}  // namespace smcpc::cli
