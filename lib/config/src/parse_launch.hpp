#pragma once
// Reading `hosts:` and `launch:`, after everything else: their keys are the
// names of the processes the rest of the scenario implies.

#include "parse.hpp"
#include "reader.hpp"

namespace smcpc::config::detail {

/// The process names of a scenario, as `hosts:` and `launch.vendors` key them.
std::vector<std::string> process_names(const Scenario& scenario);

/// Either cursor may be null (section absent).
void read_launch_sections(Reader& reader, const Cursor* hosts, const Cursor* launch,
                          ParsedScenario& out);

}  // namespace smcpc::config::detail
