#include "load_scenario.hpp"

#include "scenario_loading.hpp"

namespace smcpc::cli {

std::optional<config::Scenario> load_or_report(const Args& args) {
  return service::load_or_report(args.config, args.overrides, "smcpc");
}

}  // namespace smcpc::cli
