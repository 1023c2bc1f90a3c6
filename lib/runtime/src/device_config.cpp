#include "smcpc/runtime/device_config.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "smcpc/devices/frames.hpp"

namespace smcpc::runtime {
namespace {

std::string where(const config::Scenario& sc) {
  return "scenario '" + (sc.source.empty() ? sc.name : sc.source) + "'";
}

const config::Agent& agent_at(const config::Scenario& sc, int i) {
  if (i < 0 || static_cast<std::size_t>(i) >= sc.agents.size()) {
    throw std::invalid_argument(where(sc) + ": no agent with index " + std::to_string(i) + " (" +
                                std::to_string(sc.agents.size()) + " agents)");
  }
  return sc.agents[static_cast<std::size_t>(i)];
}

}  // namespace

devices::ThrusterLayout thruster_layout(const config::Scenario& sc) {
  devices::ThrusterLayout layout;
  if (sc.plant.thrusters.empty()) {
    layout = devices::paper_layout();
  } else {
    for (const auto& t : sc.plant.thrusters) {
      devices::Thruster d;
      d.position = {t.position[0], t.position[1]};
      d.direction = {t.direction[0], t.direction[1]};
      d.force = t.force;
      d.min_pulse = t.min_pulse;
      layout.thrusters.push_back(d);
    }
  }
  try {
    devices::validate_layout(layout);
  } catch (const std::invalid_argument& e) {
    std::string at;
    if (!sc.plant.thrusters.empty() && !sc.plant.thrusters.front().mark.source.empty()) {
      const auto& m = sc.plant.thrusters.front().mark;
      at = " (the list starts at " + m.source + ":" + std::to_string(m.line) + ":" +
           std::to_string(m.column) + ")";
    }
    throw std::invalid_argument(where(sc) + ": plant.thrusters" + at + ": " + e.what());
  }
  if (layout.thrusters.size() > devices::kMaxValves) {
    throw std::invalid_argument(where(sc) + ": plant.thrusters has " +
                                std::to_string(layout.thrusters.size()) +
                                " thrusters but a valve frame carries at most " +
                                std::to_string(devices::kMaxValves) + " (docs/protocol.md)");
  }
  return layout;
}

devices::TableParameters table_parameters(const config::Scenario& sc, int i,
                                          const devices::ThrusterLayout& layout) {
  const auto& ag = agent_at(sc, i);
  devices::TableParameters p;
  p.mass = ag.plant.mass.value_or(ag.mass);
  p.inertia = ag.plant.inertia.value_or(ag.inertia);
  p.layout = layout;
  p.min_substeps = sc.plant.substeps;
  try {
    devices::validate_table(p);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where(sc) + ": agent '" + ag.name + "': " + e.what());
  }
  return p;
}

devices::TableDisturbance table_disturbance(const config::Scenario& sc, int i) {
  agent_at(sc, i);
  const auto& d = sc.plant.disturbance;
  devices::TableDisturbance out;
  out.constant_force = {d.constant_force[0], d.constant_force[1]};
  out.constant_torque = d.constant_torque;
  out.random_force_sigma = d.random_force;
  out.thrust_error_sigma = d.thrust_error;
  out.seed = agent_seed(d.seed, i);
  return out;
}

devices::MeasurementNoise vicon_noise(const config::Scenario& sc, int i) {
  agent_at(sc, i);
  const auto& v = sc.plant.vicon;
  devices::MeasurementNoise n;
  n.sigma_x = v.noise[0];
  n.sigma_y = v.noise[1];
  n.sigma_phi = v.noise[2];
  n.dropout_probability = v.dropout;
  n.seed = agent_seed(v.seed, i);
  return n;
}

int frames_per_step(const config::Scenario& sc) {
  const double rate = sc.plant.vicon.rate;
  if (!std::isfinite(rate) || rate <= 0.0) {
    throw std::invalid_argument(where(sc) + ": plant.vicon.rate " + std::to_string(rate) +
                                " [Hz] must be finite and > 0");
  }
  const double n = std::round(sc.timing.sample_time * rate);
  // 10000 frames per step is far beyond any camera; it bounds the work.
  return static_cast<int>(std::clamp(n, 1.0, 10000.0));
}

std::vector<GatewayAgent> gateway_agents(const config::Scenario& sc,
                                         const devices::ThrusterLayout& layout) {
  std::vector<GatewayAgent> out;
  for (std::size_t i = 0; i < sc.agents.size(); ++i) {
    const auto& ag = sc.agents[i];
    out.push_back({static_cast<AgentId>(i), ag.name, layout, ag.initial.phi});
  }
  return out;
}

ActuatorGatewayOptions gateway_options(const config::Scenario& sc) {
  ActuatorGatewayOptions o;
  o.period = sc.timing.sample_time;
  o.fail_safe_steps = sc.devices.fail_safe_steps;
  int a_max = 0;
  for (const auto& ag : sc.agents) a_max = std::max(a_max, ag.actuator_delay);
  const auto in_flight = static_cast<std::size_t>(a_max) + 1;
  o.max_pending = std::max(o.max_pending, 2 * in_flight);
  o.max_step_distance = std::max<Step>(o.max_step_distance, 4 * static_cast<Step>(in_flight));
  return o;
}

std::vector<SensorAgent> sensor_agents(const config::Scenario& sc) {
  std::vector<SensorAgent> out;
  for (std::size_t i = 0; i < sc.agents.size(); ++i) {
    out.push_back({static_cast<AgentId>(i), sc.agents[i].name});
  }
  return out;
}

SensorGatewayOptions sensor_options(const config::Scenario& sc) {
  SensorGatewayOptions o;
  o.period = sc.timing.sample_time;
  o.capture_rate = frames_per_step(sc) / sc.timing.sample_time;
  return o;
}

std::uint64_t agent_seed(std::uint64_t seed, int agent) {
  // SplitMix64 (Steele, Lea, Flood 2014), one round.
  std::uint64_t z = seed + static_cast<std::uint64_t>(agent + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace smcpc::runtime
