#include "smcpc/runtime/metrics.hpp"

#include "smcpc/runtime/json_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>

namespace smcpc::runtime {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::array<const char*, 3> kAxis{"x", "y", "phi"};

// Settling, steady-state and peak figures of one error signal e[k].
ErrorMetrics error_metrics(const std::vector<double>& e, double T, double coarse, double fine) {
  ErrorMetrics m;
  const auto n = e.size();
  auto settle = [&](double band) {
    // Scan backwards for the last sample outside the band.
    for (size_t k = n; k-- > 0;) {
      if (!(std::abs(e[k]) < band)) return k + 1 < n ? static_cast<double>(k + 1) * T : kNaN;
    }
    return 0.0;
  };
  m.settle_coarse_s = settle(coarse);
  m.settle_fine_s = settle(fine);
  const size_t tail = std::max<size_t>(1, n / 10);
  m.steady_state = 0.0;
  m.peak = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double a = std::abs(e[k]);
    m.peak = std::max(m.peak, a);
    if (k + tail >= n) m.steady_state = std::max(m.steady_state, a);
  }
  return m;
}

void write_error_metrics(const ErrorMetrics& m, JsonWriter& w) {
  w.begin_object()
      .field("settle_coarse_s", m.settle_coarse_s)
      .field("settle_fine_s", m.settle_fine_s)
      .field("steady_state_error", m.steady_state)
      .field("peak_error", m.peak)
      .end_object();
}

}  // namespace

RunSummary summarize(const std::string& scenario_name, const Trajectory& tr) {
  RunSummary s;
  s.scenario = scenario_name;
  s.steps = tr.steps;
  s.sample_time = tr.sample_time;
  const size_t n_agents = tr.agents.size();
  const auto n = static_cast<size_t>(tr.steps);
  std::vector<double> e(n);
  for (size_t a = 0; a < n_agents; ++a) {
    AgentMetrics am;
    am.name = tr.agents[a];
    for (int axis = 0; axis < 3; ++axis) {
      for (size_t k = 0; k < n; ++k) e[k] = tr.error(static_cast<Step>(k), a, axis);
      const auto ax = static_cast<size_t>(axis);
      am.axes[ax] = error_metrics(e, tr.sample_time, kCoarseBand[ax], kFineBand[ax]);
      for (size_t k = 0; k < n; ++k) {
        am.peak_input[ax] =
            std::max(am.peak_input[ax], std::abs(tr.at(static_cast<Step>(k), a).input[ax]));
      }
    }
    s.agents.push_back(am);
  }
  for (int axis = 0; axis < 3; ++axis) {
    for (size_t k = 0; k < n; ++k) {
      double lo = 0.0, hi = 0.0;
      for (size_t a = 0; a < n_agents; ++a) {
        const double v = tr.error(static_cast<Step>(k), a, axis);
        lo = a == 0 ? v : std::min(lo, v);
        hi = a == 0 ? v : std::max(hi, v);
      }
      e[k] = hi - lo;
    }
    const auto ax = static_cast<size_t>(axis);
    s.formation[ax] = error_metrics(e, tr.sample_time, kCoarseBand[ax], kFineBand[ax]);
  }
  return s;
}

void write_summary_json(const RunSummary& s, std::ostream& out) {
  JsonWriter w(out);
  w.begin_object().field("scenario", s.scenario).field("steps", static_cast<long long>(s.steps));
  w.field("sample_time", s.sample_time);
  w.key("bands").begin_object();
  w.key("coarse").begin_object().field("x", kCoarseBand[0]).field("y", kCoarseBand[1]);
  w.field("phi", kCoarseBand[2]).end_object();
  w.key("fine").begin_object().field("x", kFineBand[0]).field("y", kFineBand[1]);
  w.field("phi", kFineBand[2]).end_object();
  w.end_object();
  w.key("agents").begin_object();
  for (const auto& am : s.agents) {
    w.key(am.name).begin_object();
    for (size_t axis = 0; axis < 3; ++axis) {
      w.key(kAxis[axis]);
      write_error_metrics(am.axes[axis], w);
    }
    w.key("peak_input").begin_object().field("fx", am.peak_input[0]).field("fy", am.peak_input[1]);
    w.field("torque", am.peak_input[2]).end_object();
    w.end_object();
  }
  w.end_object();
  w.key("formation").begin_object();
  for (size_t axis = 0; axis < 3; ++axis) {
    w.key(kAxis[axis]);
    write_error_metrics(s.formation[axis], w);
  }
  w.end_object();
  w.end_object();
}

void print_summary_table(const RunSummary& s, std::ostream& out) {
  char line[200];
  std::snprintf(line, sizeof line, "scenario %s: %lld steps of %.3g s\n", s.scenario.c_str(),
                static_cast<long long>(s.steps), s.sample_time);
  out << line;
  std::snprintf(line, sizeof line, "%-10s %-4s %14s %14s %14s %12s\n", "agent", "axis",
                "settle 5cm [s]", "settle 1cm [s]", "steady error", "peak |u|");
  out << line;
  auto row = [&](const std::string& who, size_t axis, const ErrorMetrics& m, double peak_u) {
    char peak[32] = "-";
    if (std::isfinite(peak_u)) std::snprintf(peak, sizeof peak, "%.4f", peak_u);
    std::snprintf(line, sizeof line, "%-10s %-4s %14.1f %14.1f %14.3e %12s\n", who.c_str(),
                  kAxis[axis], m.settle_coarse_s, m.settle_fine_s, m.steady_state, peak);
    out << line;
  };
  for (const auto& am : s.agents) {
    for (size_t axis = 0; axis < 3; ++axis) row(am.name, axis, am.axes[axis], am.peak_input[axis]);
  }
  for (size_t axis = 0; axis < 3; ++axis) row("formation", axis, s.formation[axis], kNaN);
  out << "(phi rows: bands 0.05 / 0.01 rad, error in rad, peak |torque| in N m)\n";
}

}  // namespace smcpc::runtime
