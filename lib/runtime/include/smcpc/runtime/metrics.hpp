#pragma once
// The figures the paper reports, derived from a trajectory:
// - settling time of a tracking error below a band: the earliest t after
//   which |e| stays below it to the end of the run (NaN if it never does);
//   bands 5 cm / 0.05 rad (coarse) and 1 cm / 0.01 rad (fine);
// - steady-state error (Table 4's form): the largest |e| over the last 10 %
//   of the run;
// - formation error: per step the largest pairwise difference of the agents'
//   tracking errors, max_ij |e_i - e_j|, with the same settling and
//   steady-state figures;
// - peak |force| and |torque| per agent.

#include <array>
#include <iosfwd>
#include <string>
#include <vector>

#include "smcpc/runtime/trajectory.hpp"

namespace smcpc::runtime {

struct ErrorMetrics {
  double settle_coarse_s = 0.0;  ///< [s] below 5 cm / 0.05 rad from then on
  double settle_fine_s = 0.0;    ///< [s] below 1 cm / 0.01 rad from then on
  double steady_state = 0.0;     ///< max |e| over the last 10 % of the run
  double peak = 0.0;             ///< max |e| over the run
};

struct AgentMetrics {
  std::string name;
  std::array<ErrorMetrics, 3> axes;    ///< x, y, phi
  std::array<double, 3> peak_input{};  ///< max |fx| [N], |fy| [N], |torque| [N m]
};

struct RunSummary {
  std::string scenario;
  Step steps = 0;
  double sample_time = 0.0;
  std::vector<AgentMetrics> agents;
  std::array<ErrorMetrics, 3> formation;  ///< x, y, phi
};

inline constexpr std::array<double, 3> kCoarseBand{0.05, 0.05, 0.05};
inline constexpr std::array<double, 3> kFineBand{0.01, 0.01, 0.01};

RunSummary summarize(const std::string& scenario_name, const Trajectory& trajectory);

/// summary.json (README "Outputs"); NaN is written as null.
void write_summary_json(const RunSummary& summary, std::ostream& out);
/// The same figures as a table for a terminal.
void print_summary_table(const RunSummary& summary, std::ostream& out);

}  // namespace smcpc::runtime
