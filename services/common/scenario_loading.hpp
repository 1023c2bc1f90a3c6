#pragma once
// Loading the scenario in an executable: configuration errors are printed
// (file:line:column and what was expected) and the caller exits with 2.

#include <optional>
#include <string>
#include <vector>

#include "smcpc/config/scenario.hpp"

namespace smcpc::service {

/// The scenario, or nothing after printing the diagnostics to stderr
/// prefixed with `program`.
std::optional<config::Scenario> load_or_report(const std::string& path,
                                               const std::vector<std::string>& overrides,
                                               const char* program);

}  // namespace smcpc::service
