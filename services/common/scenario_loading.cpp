#include "scenario_loading.hpp"

#include <iostream>

#include "smcpc/config/load.hpp"

namespace smcpc::service {

std::optional<config::Scenario> load_or_report(const std::string& path,
                                               const std::vector<std::string>& overrides,
                                               const char* program) {
  try {
    return config::load_scenario(path, overrides);
  } catch (const config::ConfigError& e) {
    std::cerr << e.what();
    const std::string text = e.what();
    if (!text.empty() && text.back() != '\n') std::cerr << '\n';
    std::cerr << program << ": the configuration has " << e.diagnostics().size()
              << " error(s); nothing was run\n";
    return std::nullopt;
  }
}

}  // namespace smcpc::service
