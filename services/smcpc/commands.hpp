#pragma once
// The `smcpc` subcommands, called with their parsed arguments. Each returns
// the process exit code (services/common/command_line.hpp): 0 success, 1 the
// run failed or was refused (e.g. unstable), 2 a configuration error.

#include <spdlog/logger.h>

#include "cli_args.hpp"
#include "smcpc/config/scenario.hpp"

namespace smcpc::cli {

int run_simulate(const Args& args);
int run_explain(const Args& args);
int run_launch(Args args);
/// Writes the DDS Security files of every process of the scenario into --out.
int run_security_init(const Args& args);
/// Prints every scenario key: docs/configuration.md's table, or JSON.
int run_schema(bool json);

/// The closed-loop stability check both `simulate` and `launch` make: logs
/// the spectral radii; false (after saying why on stderr) when unstable and
/// not allowed.
bool stable_or_allowed(const config::Scenario& scenario, bool allow_unstable, const char* command,
                       spdlog::logger& log);

}  // namespace smcpc::cli
