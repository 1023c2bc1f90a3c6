#pragma once
// transport.security made concrete for one process: the files of its slot in
// the directory `smcpc security init` made, checked before the participant
// exists, so that a missing or stale file is refused with its path and what
// to do rather than left to the vendor's log; and the run's opaque names.

#include <filesystem>
#include <string>

#include "smcpc/config/scenario.hpp"
#include "smcpc/transport/dds_bus.hpp"

namespace smcpc::service {

/// transport.security.dir, relative to the scenario file's directory;
/// empty when the scenario has no transport.security.
std::filesystem::path security_dir(const config::Scenario& scenario);

/// The file of the run's opaque-name key in a security directory.
std::filesystem::path names_key_file(const std::filesystem::path& dir);

/// Without transport.security, nothing. With it: `options.security` becomes
/// the files of `process_id` (a topology process id, or "launcher"), and
/// its topics, run and partitions get their opaque names (opaque_names.hpp);
/// call it after the routes and the run are set. Throws
/// std::invalid_argument naming the scenario file and the file when one is
/// missing, when the directory was made for another DDS domain, or when
/// the run has no id (the permissions grant run partitions only).
void apply_security(const config::Scenario& scenario, const std::string& process_id,
                    transport::DdsOptions& options);

}  // namespace smcpc::service
