#include "smcpc/runtime/agent_plan.hpp"

#include <algorithm>
#include <stdexcept>

#include "smcpc/control/observer_gain.hpp"
#include "smcpc/control/sliding_mode.hpp"

namespace smcpc::runtime {
namespace {

control::Vector3 vec(const config::Vec3& v) {
  return {v[0], v[1], v[2]};
}

// The delays a controller compensates: the real ones, or none when prediction
// is off (the uncompensated baseline treats y(k-s) as y(k) and its command as
// applied at once).
int model_a(const config::Agent& ag) {
  return ag.controller.prediction ? ag.actuator_delay : 0;
}
int model_s(const config::Agent& ag) {
  return ag.controller.prediction ? ag.sensor_delay : 0;
}

}  // namespace

int paper_cbar(const config::Scenario& sc, int i) {
  const auto nb = sc.neighbor_indices(i);
  if (nb.empty()) return 0;
  int abar = 0, c_max = 0;
  for (int j : nb) {
    abar = std::max(abar, model_a(sc.agents[static_cast<size_t>(j)]));
    c_max = std::max(c_max, sc.controller_delay(i, j));
  }
  return std::max(0, abar - model_a(sc.agents[static_cast<size_t>(i)]) + c_max);
}

int prediction_extension(const config::Scenario& sc, int i) {
  const auto& me = sc.agents[static_cast<size_t>(i)];
  const int a_i = model_a(me);
  int cbar = paper_cbar(sc, i);
  // Every reader m of i's prediction needs rows up to (k - c_mi) + c_mi + a_m + Ny_m
  // from a packet sent at k - c_mi that ends at (k - c_mi) + a_i + Ny_i + cbar_i.
  for (int m = 0; m < static_cast<int>(sc.agents.size()); ++m) {
    const auto reads = sc.neighbor_indices(m);
    if (std::find(reads.begin(), reads.end(), i) == reads.end()) continue;
    const auto& reader = sc.agents[static_cast<size_t>(m)];
    LinkImpairment link(sc, config::Flow::prediction, i, m);
    const int slack = link.max_extra() + (link.lossy() ? config::kLossBridgeSteps : 0);
    const int need = sc.controller_delay(m, i) + slack + model_a(reader) + reader.controller.Ny -
                     a_i - me.controller.Ny;
    cbar = std::max(cbar, need);
  }
  return cbar;
}

std::vector<AgentPlan> plan_agents(const config::Scenario& sc) {
  std::vector<AgentPlan> plans;
  const double T = sc.timing.sample_time;
  for (int i = 0; i < static_cast<int>(sc.agents.size()); ++i) {
    const auto& ag = sc.agents[static_cast<size_t>(i)];
    const auto& cc = ag.controller;
    AgentPlan p;
    p.index = i;
    p.paper_cbar = paper_cbar(sc, i);
    p.name = ag.name;
    p.a = ag.actuator_delay;
    p.s = ag.sensor_delay;
    p.neighbor_timeout = cc.neighbor_timeout;
    p.hold_command_tail = cc.command_tail == config::CommandTail::hold;
    p.plant = control::make_abs_model(ag.mass, ag.inertia, T);
    p.initial = {ag.initial.x, ag.initial.y, ag.initial.phi};

    control::ControllerSpec& spec = p.controller;
    spec.model = p.plant;  // the controller's model equals the plant here
    spec.gains.q = vec(cc.q);
    spec.gains.c = vec(cc.c);
    spec.gains.eps = vec(cc.eps);
    for (int axis = 0; axis < 3; ++axis) {
      spec.gains.zeta[axis] =
          cc.zeta ? (*cc.zeta)[static_cast<size_t>(axis)]
                  : control::default_zeta(spec.gains.q[axis], spec.gains.eps[axis], T);
    }
    spec.L = cc.observer.kind == config::ObserverKind::kalman
                 ? control::kalman_gain(spec.model, vec(cc.observer.process_noise),
                                        vec(cc.observer.measurement_noise))
                 : control::pole_placement_gain(spec.model, cc.observer.poles);
    spec.shape = {model_a(ag), model_s(ag), cc.Nu, cc.Ny, prediction_extension(sc, i)};
    spec.W_self = vec(cc.W_self);
    spec.reference = ag.reference;
    spec.cooperation = cc.cooperation;
    spec.saturation = cc.saturation;
    const int my_cloud = sc.cloud_of(i);
    for (int j : sc.neighbor_indices(i)) {
      spec.neighbors.push_back({vec(cc.W_neighbor), sc.agents[static_cast<size_t>(j)].reference});
      p.neighbors.push_back({j, sc.controller_delay(i, j), sc.cloud_of(j) == my_cloud,
                             LinkImpairment(sc, config::Flow::prediction, j, i)});
    }
    p.pose_link = LinkImpairment(sc, config::Flow::pose, i, i);
    spec.observer_history = static_cast<std::size_t>(kObserverMemorySteps) +
                            static_cast<std::size_t>(p.pose_link.max_extra());
    p.command_link = LinkImpairment(sc, config::Flow::command, i, i);
    plans.push_back(std::move(p));
  }
  return plans;
}

std::vector<control::LoopAgent> loop_agents(const std::vector<AgentPlan>& plans) {
  std::vector<control::LoopAgent> out;
  for (const auto& p : plans) {
    control::LoopAgent la;
    la.spec = p.controller;
    la.plant = p.plant;
    la.a = p.a;
    la.s = p.s;
    for (const auto& n : p.neighbors) {
      la.neighbors.push_back(n.agent);
      la.c.push_back(n.delay);
    }
    out.push_back(std::move(la));
  }
  return out;
}

std::vector<int> controller_order(const std::vector<AgentPlan>& plans) {
  std::vector<std::vector<int>> nb, dl;
  for (const auto& p : plans) {
    nb.emplace_back();
    dl.emplace_back();
    for (const auto& n : p.neighbors) {
      nb.back().push_back(n.agent);
      dl.back().push_back(n.delay);
    }
  }
  return control::zero_delay_order(nb, dl);
}

}  // namespace smcpc::runtime
