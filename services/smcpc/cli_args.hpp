#pragma once
// Command-line arguments shared by the `smcpc` subcommands.

#include <optional>
#include <string>
#include <vector>

#include "arg_walker.hpp"

namespace smcpc::cli {

struct Args {
  std::string config;                  ///< the scenario file
  std::vector<std::string> overrides;  ///< --set key=value, in order
  std::optional<std::string> out;      ///< --out DIR
  std::optional<std::string> vendor;   ///< --vendor V (launch)
  std::optional<std::string> host;     ///< --host H (launch)
  bool allow_unstable = false;         ///< --allow-unstable
  bool json = false;                   ///< --json
  bool matrices = false;               ///< --matrices
  bool help = false;                   ///< --help / -h
};

/// Thrown for a malformed command line (shared with the daemons).
using UsageError = service::UsageError;

/// Parses argv[first..argc); `allowed` lists the flags this subcommand takes.
Args parse_args(int argc, char** argv, int first, const std::vector<std::string>& allowed);

/// A subcommand's arguments (argv[2..]), or the exit code to return now:
/// 0 after printing `usage` for --help, 2 after a usage error. `require_out`
/// makes --out DIR mandatory.
struct Parsed {
  Args args;
  int exit_code = -1;  ///< >= 0: return it
};
Parsed parse_subcommand(int argc, char** argv, const char* name, const char* usage,
                        const std::vector<std::string>& allowed, bool require_out = false);

}  // namespace smcpc::cli
