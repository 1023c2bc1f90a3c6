#pragma once
// The `smcpc` subcommands. Each returns the process exit code:
// 0 success, 1 the run failed or was refused (e.g. unstable), 2 bad usage or
// a configuration error.

namespace smcpc::cli {

int run_simulate(int argc, char** argv);
int run_explain(int argc, char** argv);

}  // namespace smcpc::cli
