#include "load_scenario.hpp"

#include <iostream>

#include "smcpc/config/load.hpp"

namespace smcpc::cli {

std::optional<config::Scenario> load_or_report(const Args& args) {
  try {
    return config::load_scenario(args.config, args.overrides);
  } catch (const config::ConfigError& e) {
    std::cerr << e.what();
    const std::string text = e.what();
    if (!text.empty() && text.back() != '\n') std::cerr << '\n';
    std::cerr << "smcpc: the configuration has " << e.diagnostics().size()
              << " error(s); nothing was run\n";
    return std::nullopt;
  }
}

}  // namespace smcpc::cli
