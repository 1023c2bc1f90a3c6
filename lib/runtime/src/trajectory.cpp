#include "smcpc/runtime/trajectory.hpp"

#include <cstdio>
#include <ostream>

namespace smcpc::runtime {

Recorder::Recorder(const config::Scenario& scenario, Bus& bus) : scenario_(scenario) {
  for (const auto& a : scenario.agents) trajectory_.agents.push_back(a.name);
  trajectory_.sample_time = scenario.timing.sample_time;
  trajectory_.steps = scenario.timing.steps();
  trajectory_.rows.resize(static_cast<size_t>(trajectory_.steps) * trajectory_.agents.size());
  bus.subscribe(Handler<TruthSample>([this](const TruthSample& t) {
    if (t.step < 0 || t.step >= trajectory_.steps || t.agent >= trajectory_.agents.size()) return;
    auto& row = trajectory_.at(t.step, t.agent);
    row.state = t.state;
    row.input = t.input;
    const double time = static_cast<double>(t.step) * trajectory_.sample_time;
    const auto& ref = scenario_.agents[t.agent].reference;
    for (size_t axis = 0; axis < 3; ++axis)
      row.reference[axis] = control::evaluate(ref[axis], time).value;
    row.recorded = true;
  }));
}

std::size_t Recorder::missing_rows() const {
  std::size_t n = 0;
  for (const auto& r : trajectory_.rows) n += r.recorded ? 0 : 1;
  return n;
}

void write_trajectory_csv(const Trajectory& tr, std::ostream& out) {
  out << "t,step,agent,x,y,phi,vx,vy,omega,x_ref,y_ref,phi_ref,fx,fy,torque\n";
  char buf[32];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out << ',' << buf;
  };
  for (Step k = 0; k < tr.steps; ++k) {
    for (size_t a = 0; a < tr.agents.size(); ++a) {
      const auto& r = tr.at(k, a);
      std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(k) * tr.sample_time);
      out << buf << ',' << k << ',' << tr.agents[a];
      for (double v : r.state) num(v);
      for (double v : r.reference) num(v);
      for (double v : r.input) num(v);
      out << '\n';
    }
  }
}

}  // namespace smcpc::runtime
