#pragma once
// Whole-scenario checks: names resolve, placement is unique, every neighbour
// pair has a delay, and the delays make a schedule that can run.

#include "diagnostics.hpp"
#include "parse.hpp"

namespace smcpc::config::detail {

void validate_scenario(const ParsedScenario& parsed, Diagnostics& diagnostics);

}  // namespace smcpc::config::detail
