#pragma once
// What each process of a scenario may publish and subscribe under DDS
// Security: the topology's plan (runtime/topology.hpp) as permission grants,
// so that the permissions allow exactly what the processes do.

#include "opaque_names.hpp"
#include "smcpc/config/scenario.hpp"
#include "smcpc/security/security_dir.hpp"

namespace smcpc::service {

/// The id of the launcher's own slot: its look for other runs reads the
/// status of every run and writes nothing.
inline constexpr const char* kLauncherSlot = "launcher";

/// A member per topology process plus the launcher. A process publishes
/// the topics it writes and subscribes to those it reads, each in its own
/// partitions only (a cloud node: commands and predictions in its agents'
/// partition; the sensor gateway: poses in every partition), within the
/// scenario's run: transport.run_id when given, else any run ("smcpc/run/*",
/// since smcpc launch makes a new run id per launch); every topic, partition
/// and run id by its opaque name.
security::Plan security_plan(const config::Scenario& scenario, const OpaqueNames& names);

}  // namespace smcpc::service
