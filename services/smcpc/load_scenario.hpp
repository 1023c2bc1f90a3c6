#pragma once
// Loading a scenario for a subcommand: configuration errors are printed
// (file:line:column and what was expected) and become exit code 2.

#include <optional>

#include "cli_args.hpp"
#include "smcpc/config/scenario.hpp"

namespace smcpc::cli {

/// The scenario, or nothing after printing the diagnostics to stderr.
std::optional<config::Scenario> load_or_report(const Args& args);

}  // namespace smcpc::cli
