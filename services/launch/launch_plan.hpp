#pragma once
// What `smcpc launch` starts, worked out without starting anything: which
// processes of the topology run on this host, and each one's command line,
// restart policy and stop order. Pure (no I/O), so that every command line
// is unit-tested (tests/launch/launch_plan_test.cpp).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "child_spec.hpp"
#include "smcpc/config/scenario.hpp"
#include "smcpc/runtime/topology.hpp"

namespace smcpc::launch {

/// The executable of each kind of process: "smcpc-plant", ...
const char* program_of(runtime::ProcessKind kind);

/// launch.restart's policy for that kind of process (never by default).
RestartPolicy restart_policy(const config::Scenario& scenario, runtime::ProcessKind kind);

/// The processes the topology places on `host`, and the others as
/// "<id> on <their host>" (for the log).
struct HostShare {
  std::vector<const runtime::ProcessPlan*> here;
  std::vector<std::string> elsewhere;
};
HostShare processes_on(const runtime::Topology& topology, const std::string& host);

/// What every child's command line shares.
struct LaunchRequest {
  std::filesystem::path bin_dir;       ///< where the smcpc-* executables are
  std::string config;                  ///< the scenario file, as the children read it
  std::vector<std::string> overrides;  ///< --set key=value, passed on in order
  std::filesystem::path out;           ///< the run's output directory
  std::optional<double> clock_skew{};  ///< --clock-skew S, passed to every child
};

/// The run's identity (transport.run_id) when the scenario gives none: the
/// scenario's name (only letters, digits, '-' and '_' kept, at most 40)
/// and, when every process runs on this host, `nonce` in hex (each launch
/// its own); when launch.hosts places some elsewhere, a hash of the scenario
/// file's bytes instead, so that the launchers of one run on several hosts
/// agree without talking. The scenario's own id wins.
std::string run_id(const config::Scenario& scenario, bool several_hosts,
                   std::string_view file_bytes, std::uint64_t nonce);

/// The child of one process: `<bin>/<program> --config FILE [--set ...]...`,
/// then what its kind needs (--node CLOUD, --gateway NAME, --out DIR for the
/// recorder, --stats OUT/stats/<id>.json for the others) and, in realtime,
/// --await-peers: every process waits for its peers, then the plant chooses
/// the epoch and the others take it from its status, so that step 0 comes
/// after everyone is ready however long the start took, on every host.
ChildSpec child_spec(const config::Scenario& scenario, const runtime::ProcessPlan& process,
                     const LaunchRequest& request);

}  // namespace smcpc::launch
