#pragma once
// Whole-scenario checks: names resolve, placement is unique, every neighbour
// pair has a delay, the delays make a schedule that can run, and the actuator
// gateways drive every agent exactly once. (Whether plant.thrusters positively
// spans the wrench space is smcpc::devices::validate_layout's to decide, in
// the service that builds the plant: lib/config does not depend on lib/devices.)

#include "diagnostics.hpp"
#include "parse.hpp"

namespace smcpc::config::detail {

void validate_scenario(const ParsedScenario& parsed, Diagnostics& diagnostics);

}  // namespace smcpc::config::detail
