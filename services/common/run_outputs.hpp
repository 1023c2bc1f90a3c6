#pragma once
// The results of a run, as `smcpc simulate` and the recorder of a launched
// run both write them: DIR/trajectory.csv and DIR/summary.json (README
// "Outputs"), and the summary table on `table` when given.

#include <filesystem>
#include <iosfwd>
#include <string>

#include "smcpc/runtime/trajectory.hpp"

namespace smcpc::service {

/// Creates `dir` if needed. Throws std::runtime_error naming the path when
/// it cannot create or write.
void write_run_outputs(const std::filesystem::path& dir, const std::string& scenario,
                       const runtime::Trajectory& trajectory, std::ostream* table);

}  // namespace smcpc::service
