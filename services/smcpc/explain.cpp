// smcpc explain: what a control engineer checks before running a scenario.

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "cli_args.hpp"
#include "commands.hpp"
#include "load_scenario.hpp"
#include "smcpc/control/network_loop.hpp"
#include "smcpc/runtime/agent_plan.hpp"
#include "smcpc/runtime/json_writer.hpp"

namespace smcpc::cli {
namespace {

constexpr const char* kAxes[] = {"x", "y", "phi"};

// Everything explain reports about one agent, computed once for both formats.
struct AgentReport {
  const runtime::AgentPlan* plan = nullptr;
  std::string cloud;
  Eigen::VectorXcd observer_poles;
  double one_minus_qT[3];
  double band_needed[3];  // eq. 47 outside the band needs zeta >= eps T / (2 - qT)
};

struct NeighborSource {
  std::string kind;  // "d" or "n"
  std::string via;   // cloud or link
};

NeighborSource neighbor_source(const config::Scenario& sc, int i, int j) {
  const int ci = sc.cloud_of(i), cj = sc.cloud_of(j);
  if (ci == cj) return {"d", sc.clouds[static_cast<size_t>(ci)].name};
  return {"n", sc.clouds[static_cast<size_t>(ci)].name + "<->" +
                   sc.clouds[static_cast<size_t>(cj)].name};
}

void write_matrix(runtime::JsonWriter& w, const Eigen::MatrixXd& m) {
  w.begin_array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    w.begin_array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) w.value(m(r, c));
    w.end_array();
  }
  w.end_array();
}

void print_matrix(std::ostream& out, const char* name, const Eigen::MatrixXd& m) {
  Eigen::IOFormat fmt(6, 0, " ", "\n", "      [", "]");
  out << "    " << name << " (" << m.rows() << "x" << m.cols() << "):\n" << m.format(fmt) << "\n";
}

template <typename F>
void for_each_matrix(const control::AgentController& ctrl, F&& f) {
  const auto& p = ctrl.predictor();
  f("E_Y", p.E_Y), f("F_Y", p.F_Y), f("G_Y", p.G_Y), f("H_Y", p.H_Y);
  f("E_S", p.E_S), f("F_S", p.F_S), f("G_S", p.G_S), f("H_S", p.H_S);
  f("E_V", p.E_V), f("F_V", p.F_V), f("G_V", p.G_V), f("H_V", p.H_V);
  f("M", ctrl.M()), f("Gamma_inv", ctrl.gamma_inverse());
}

// network.impairments: the loop at one constant extra delay e on every
// impaired link (each link's own range clamps e), as the controller handles
// it: a pose e steps late is a sensor delay of s + e that the observer's
// re-run compensates (a controller compensating s + e, docs/network.md); a
// prediction e late is c_ij + e, its rows looked up by step; a command e
// late with controller.command_tail: hold is an actuator delay of a + e
// applying the first element. Losses, and switching between delays from
// sample to sample, are not covered.
struct ImpairedVerdict {
  int extra = 0;
  control::LoopSpectrum spectrum;
};

struct ImpairedReport {
  std::vector<ImpairedVerdict> verdicts;  // e = 0 .. the largest extra delay
  bool lossy = false;                     // some link loses samples
  bool predicted_tail_delayed = false;  // command_tail: predicted with late commands: not modelled
};

int clamp_extra(int e, const runtime::LinkImpairment& link) {
  return std::clamp(e, link.min_extra(), link.max_extra());
}

ImpairedReport impaired_report(const std::vector<runtime::AgentPlan>& plans) {
  ImpairedReport r;
  int most = 0;
  for (const auto& p : plans) {
    most = std::max({most, p.pose_link.max_extra(), p.command_link.max_extra()});
    r.lossy = r.lossy || p.pose_link.lossy() || p.command_link.lossy();
    for (const auto& n : p.neighbors) {
      most = std::max(most, n.link.max_extra());
      r.lossy = r.lossy || n.link.lossy();
    }
    r.predicted_tail_delayed =
        r.predicted_tail_delayed || (!p.hold_command_tail && p.command_link.max_extra() > 0);
  }
  if (most == 0 || r.predicted_tail_delayed) return r;
  for (int e = 0; e <= most; ++e) {
    auto loop = runtime::loop_agents(plans);
    for (std::size_t i = 0; i < plans.size(); ++i) {
      const auto& p = plans[i];
      auto& la = loop[i];
      const int pose = clamp_extra(e, p.pose_link);
      la.s += pose;
      la.spec.shape.s += pose;
      la.a += clamp_extra(e, p.command_link);
      for (std::size_t m = 0; m < p.neighbors.size(); ++m)
        la.c[m] += clamp_extra(e, p.neighbors[m].link);
    }
    r.verdicts.push_back({e, control::closed_loop_spectrum(loop)});
  }
  return r;
}

void write_impaired_json(runtime::JsonWriter& w, const ImpairedReport& r) {
  w.key("impairments").begin_object();
  w.field("losses_covered", false).field("switching_covered", false);
  w.field("modelled", !r.predicted_tail_delayed);
  w.key("constant_extra_delay").begin_array();
  for (const auto& v : r.verdicts) {
    w.begin_object().field("extra", v.extra).field("stable", v.spectrum.stable());
    w.key("spectral_radius").begin_object();
    for (size_t a = 0; a < 3; ++a) {
      w.field(kAxes[a], std::max(v.spectrum.inside_band[a], v.spectrum.outside_band[a]));
    }
    w.end_object().end_object();
  }
  w.end_array().end_object();
}

void write_impaired_text(std::ostream& out, const ImpairedReport& r) {
  out << "\nwith network.impairments:\n";
  if (r.predicted_tail_delayed) {
    out << "  commands are delayed with controller.command_tail: predicted: an actuator then "
           "applies later elements of U-hat, which this analysis does not model; no verdict\n";
  }
  char line[256];
  for (const auto& v : r.verdicts) {
    std::snprintf(
        line, sizeof line,
        "  constant extra delay %d step(s): spectral radius x %.6f, y %.6f, phi %.6f: %s\n",
        v.extra, std::max(v.spectrum.inside_band[0], v.spectrum.outside_band[0]),
        std::max(v.spectrum.inside_band[1], v.spectrum.outside_band[1]),
        std::max(v.spectrum.inside_band[2], v.spectrum.outside_band[2]),
        v.spectrum.stable() ? "stable" : "UNSTABLE");
    out << line;
  }
  out << "  each verdict holds for that delay held constant on every impaired link; switching "
         "between delays from sample to sample"
      << (r.lossy ? ", and lost samples," : "") << " are not covered by it\n";
}

void write_json(std::ostream& out, const config::Scenario& sc,
                const std::vector<AgentReport>& reports, const control::LoopSpectrum& spec,
                const ImpairedReport* impaired, bool matrices) {
  runtime::JsonWriter w(out);
  w.begin_object().field("scenario", sc.name).field("sample_time", sc.timing.sample_time);
  w.field("steps", static_cast<long long>(sc.timing.steps()));
  w.key("agents").begin_array();
  for (const auto& r : reports) {
    const auto& p = *r.plan;
    const auto& sh = p.controller.shape;
    w.begin_object().field("name", p.name).field("cloud", r.cloud);
    w.key("delays").begin_object().field("s", p.s).field("a", p.a).field("tau", p.a + p.s);
    w.field("cbar", sh.cbar).field("cbar_paper", p.paper_cbar);
    w.field("compensated_a", sh.a).field("compensated_s", sh.s);
    w.key("c").begin_array();
    for (const auto& n : p.neighbors) {
      const auto src = neighbor_source(sc, p.index, n.agent);
      w.begin_object().field("neighbor", sc.agents[static_cast<size_t>(n.agent)].name);
      w.field("delay", n.delay).field("from", src.kind).field("via", src.via).end_object();
    }
    w.end_array().end_object();
    w.key("horizon").begin_object().field("Nu", sh.Nu).field("Ny", sh.Ny).end_object();
    w.key("zeta").begin_object();
    for (int a = 0; a < 3; ++a) w.field(kAxes[a], p.controller.gains.zeta[a]);
    w.end_object();
    w.key("observer").begin_object().key("L");
    write_matrix(w, p.controller.L);
    w.key("poles").begin_array();
    for (Eigen::Index k = 0; k < r.observer_poles.size(); ++k) {
      w.begin_object()
          .field("re", r.observer_poles[k].real())
          .field("im", r.observer_poles[k].imag());
      w.end_object();
    }
    w.end_array().end_object();
    w.key("reaching_law").begin_object();
    for (int a = 0; a < 3; ++a) {
      w.key(kAxes[a]).begin_object().field("one_minus_qT", r.one_minus_qT[a]);
      w.field("zeta_min_eq47", r.band_needed[a]);
      w.field("holds", r.one_minus_qT[a] > 0 && p.controller.gains.zeta[a] >= r.band_needed[a]);
      w.end_object();
    }
    w.end_object();
    if (matrices) {
      w.key("matrices").begin_object();
      const control::AgentController ctrl(p.controller);
      for_each_matrix(ctrl, [&](const char* name, const Eigen::MatrixXd& m) {
        w.key(name);
        write_matrix(w, m);
      });
      w.end_object();
    }
    w.end_object();
  }
  w.end_array();
  w.key("stability").begin_object().field("stable", spec.stable());
  w.field("state_dimension", spec.state_dimension);
  w.key("spectral_radius").begin_object();
  for (size_t a = 0; a < 3; ++a) {
    w.field(kAxes[a], std::max(spec.inside_band[a], spec.outside_band[a]));
  }
  w.end_object();
  w.key("inside_band").begin_object();
  for (size_t a = 0; a < 3; ++a) w.field(kAxes[a], spec.inside_band[a]);
  w.end_object();
  w.key("outside_band").begin_object();
  for (size_t a = 0; a < 3; ++a) w.field(kAxes[a], spec.outside_band[a]);
  w.end_object();
  w.end_object();
  if (impaired) write_impaired_json(w, *impaired);
  w.end_object();
}

void write_text(std::ostream& out, const config::Scenario& sc,
                const std::vector<AgentReport>& reports, const control::LoopSpectrum& spec,
                const ImpairedReport* impaired, bool matrices) {
  char line[256];
  std::snprintf(line, sizeof line, "scenario %s: T = %g s, %lld steps, %zu agents on %zu clouds\n",
                sc.name.c_str(), sc.timing.sample_time, static_cast<long long>(sc.timing.steps()),
                sc.agents.size(), sc.clouds.size());
  out << line;
  for (const auto& r : reports) {
    const auto& p = *r.plan;
    const auto& sh = p.controller.shape;
    const auto& g = p.controller.gains;
    out << "\nagent " << p.name << " on " << r.cloud << "\n";
    std::snprintf(line, sizeof line, "  delays [steps]: s = %d, a = %d, tau = %d, cbar = %d%s\n",
                  p.s, p.a, p.a + p.s, sh.cbar,
                  sh.tau() == p.a + p.s ? "" : " (prediction off: compensates none)");
    out << line;
    if (sh.cbar != p.paper_cbar) {
      std::snprintf(line, sizeof line,
                    "    (eq. 26 gives cbar = %d; raised to %d so that every reader of this "
                    "agent's prediction finds its rows)\n",
                    p.paper_cbar, sh.cbar);
      out << line;
    }
    for (const auto& n : p.neighbors) {
      const auto src = neighbor_source(sc, p.index, n.agent);
      out << "    c(" << p.name << "," << sc.agents[static_cast<size_t>(n.agent)].name
          << ") = " << n.delay << " from " << src.kind << " (" << src.via << ")\n";
    }
    std::snprintf(line, sizeof line, "  horizons: N_u = %d, N_y = %d\n", sh.Nu, sh.Ny);
    out << line;
    std::snprintf(line, sizeof line, "  zeta: x %.6g, y %.6g, phi %.6g\n", g.zeta[0], g.zeta[1],
                  g.zeta[2]);
    out << line;
    out << "  observer L:\n"
        << p.controller.L.format(Eigen::IOFormat(6, 0, " ", "\n", "    [", "]")) << "\n";
    out << "  eigenvalues of A - L C:";
    for (Eigen::Index k = 0; k < r.observer_poles.size(); ++k) {
      std::snprintf(line, sizeof line, " %.6g%+.6gi", r.observer_poles[k].real(),
                    r.observer_poles[k].imag());
      out << line;
    }
    out << "\n  reaching law (eq. 45):\n";
    for (int a = 0; a < 3; ++a) {
      const bool ok = r.one_minus_qT[a] > 0 && g.zeta[a] >= r.band_needed[a];
      std::snprintf(
          line, sizeof line,
          "    %-3s 1 - qT = %.6g > 0; eq. 47 outside the band needs zeta >= eps T/(2 - qT) "
          "= %.6g: %s\n",
          kAxes[a], r.one_minus_qT[a], r.band_needed[a], ok ? "holds" : "FAILS");
      out << line;
    }
    if (matrices) {
      const control::AgentController ctrl(p.controller);
      for_each_matrix(
          ctrl, [&](const char* name, const Eigen::MatrixXd& m) { print_matrix(out, name, m); });
    }
  }
  out << "\nstability of the networked closed loop (" << spec.state_dimension << " states):\n";
  for (size_t a = 0; a < 3; ++a) {
    std::snprintf(line, sizeof line, "  %-3s spectral radius %.6f inside the band, %.6f outside\n",
                  kAxes[a], spec.inside_band[a], spec.outside_band[a]);
    out << line;
  }
  out << (spec.stable() ? "verdict: stable\n"
                        : "verdict: UNSTABLE (simulate refuses it without --allow-unstable)\n");
  if (impaired) write_impaired_text(out, *impaired);
}

}  // namespace

int run_explain(const Args& args) {
  const auto scenario = load_or_report(args);
  if (!scenario) return service::kExitUsage;
  const auto plans = runtime::plan_agents(*scenario);
  std::vector<AgentReport> reports;
  const double T = scenario->timing.sample_time;
  for (const auto& p : plans) {
    AgentReport r;
    r.plan = &p;
    r.cloud = scenario->clouds[static_cast<size_t>(scenario->cloud_of(p.index))].name;
    const control::Matrix6 closed = p.controller.model.A - p.controller.L * p.controller.model.C;
    r.observer_poles = Eigen::EigenSolver<control::Matrix6>(closed, false).eigenvalues();
    for (int a = 0; a < 3; ++a) {
      const double q = p.controller.gains.q[a];
      r.one_minus_qT[a] = 1.0 - q * T;
      r.band_needed[a] = p.controller.gains.eps[a] * T / (2.0 - q * T);
    }
    reports.push_back(r);
  }
  const auto spectrum = control::closed_loop_spectrum(runtime::loop_agents(plans));
  std::optional<ImpairedReport> impaired;
  if (!scenario->network.impairments.empty()) impaired = impaired_report(plans);
  const ImpairedReport* imp = impaired ? &*impaired : nullptr;
  if (args.json) {
    write_json(std::cout, *scenario, reports, spectrum, imp, args.matrices);
  } else {
    write_text(std::cout, *scenario, reports, spectrum, imp, args.matrices);
  }
  return 0;
}

}  // namespace smcpc::cli
