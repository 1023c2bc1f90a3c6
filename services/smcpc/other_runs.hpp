#pragma once
// Before `smcpc launch` starts anything: other runs that are live on the
// same DDS domain, seen by listening to every run's status topic for a
// moment. Each run's processes are in its own DDS partitions
// (transport.run_id), so this run stays apart from them whatever they are;
// the launcher names them so that nobody wonders why a domain is busy.

#include <chrono>
#include <map>
#include <set>
#include <string>

#include "smcpc/config/scenario.hpp"

namespace smcpc::cli {

/// Run id -> the processes of it that reported a status.
using LiveRuns = std::map<std::string, std::set<std::string>>;

/// Listens for `how_long` with a bus of `vendor` that only watches, and
/// returns every run other than `own_run` that reported a status.
LiveRuns find_other_runs(const config::Scenario& scenario, const std::string& vendor,
                         const std::string& own_run, std::chrono::milliseconds how_long);

}  // namespace smcpc::cli
