#pragma once
// A check for the files Fast DDS's shared-memory transport leaves behind
// when a process dies without deleting its participant.

#include <filesystem>
#include <string>
#include <vector>

namespace smcpc::launch {

/// The entries of `dir` that Fast DDS 2.x shared memory creates: segments
/// and port files "fastrtps_*", their semaphores "sem.fastrtps_*", and the
/// data-sharing segments "fast_datasharing_*". Full paths, sorted; empty
/// when `dir` does not exist. Throws std::filesystem::filesystem_error when
/// it exists but cannot be read.
///
/// Our DDS profiles disable both, so a run must leave none: compare the
/// answer before and after a run (other Fast DDS processes on the machine
/// may own entries). There is deliberately no removal here: the names carry
/// no owner, and only Fast DDS can tell an abandoned segment from one in use
/// (`fastdds shm clean`).
std::vector<std::string> fastdds_shm_leftovers(const std::filesystem::path& dir = "/dev/shm");

}  // namespace smcpc::launch
