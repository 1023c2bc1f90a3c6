#pragma once
// Loading a scenario file: YAML -> Scenario, with command-line overrides and
// full validation. A scenario that loads is internally consistent (every name
// resolves, every neighbour pair has a delay, every gain is in range), so the
// services never have to re-check it.

#include <stdexcept>
#include <string>
#include <vector>

#include "smcpc/config/scenario.hpp"

namespace smcpc::config {

/// One problem found in a scenario: where it is and what was expected.
struct Diagnostic {
  SourceMark mark;
  std::string message;
};

/// "<source>: line <line>, column <column>: <message>".
std::string format_diagnostic(const Diagnostic& diagnostic);

/// Every problem found in one load (the loader does not stop at the first).
/// what() holds one format_diagnostic() line per diagnostic.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// Reads and validates the scenario at `path`. Each override is
/// "key.path=value" (the CLI's --set): segments split on '.', a segment in a
/// list selects the element whose `name` equals it or a numeric index, the
/// value is YAML, and missing map keys are created. Throws ConfigError.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// As load_scenario(), from text; `source_name` is used in diagnostics, as
/// Scenario::source, and (its stem) as the default name.
Scenario load_scenario_from_string(const std::string& yaml_text, const std::string& source_name,
                                   const std::vector<std::string>& overrides = {});

}  // namespace smcpc::config
