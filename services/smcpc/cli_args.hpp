#pragma once
// Command-line arguments shared by the `smcpc` subcommands.

#include <optional>
#include <string>
#include <vector>

namespace smcpc::cli {

struct Args {
  std::string config;                  ///< the scenario file
  std::vector<std::string> overrides;  ///< --set key=value, in order
  std::optional<std::string> out;      ///< --out DIR
  bool allow_unstable = false;         ///< --allow-unstable
  bool json = false;                   ///< --json
  bool matrices = false;               ///< --matrices
  bool help = false;                   ///< --help / -h
};

/// Thrown for a malformed command line; the message says what was expected.
struct UsageError {
  std::string message;
};

/// Parses argv[first..argc); `allowed` lists the flags this subcommand takes.
Args parse_args(int argc, char** argv, int first, const std::vector<std::string>& allowed);

}  // namespace smcpc::cli
