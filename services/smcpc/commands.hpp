#pragma once
// The `smcpc` subcommands. Each returns the process exit code:
// 0 success, 1 the run failed or was refused (e.g. unstable), 2 bad usage or
// a configuration error.

#include <spdlog/logger.h>

#include "smcpc/config/scenario.hpp"

namespace smcpc::cli {

int run_simulate(int argc, char** argv);
int run_explain(int argc, char** argv);
int run_launch(int argc, char** argv);

/// The closed-loop stability check both `simulate` and `launch` make: logs
/// the spectral radii; false (after saying why on stderr) when unstable and
/// not allowed.
bool stable_or_allowed(const config::Scenario& scenario, bool allow_unstable, const char* command,
                       spdlog::logger& log);

}  // namespace smcpc::cli
