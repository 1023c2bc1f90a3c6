#pragma once
// From the scenario's plant and devices sections to the parameters of the
// device models (lib/devices) and the runtime's device cores. Set-up only:
// every function may allocate and throws std::invalid_argument naming the
// scenario and the value at fault.

#include <cstdint>
#include <vector>

#include "smcpc/config/scenario.hpp"
#include "smcpc/devices/measurement.hpp"
#include "smcpc/devices/table.hpp"
#include "smcpc/devices/thrusters.hpp"
#include "smcpc/runtime/actuator_gateway_core.hpp"
#include "smcpc/runtime/sensor_gateway_core.hpp"

namespace smcpc::runtime {

/// plant.thrusters as a layout (the paper's six valves when the list is
/// empty), checked with devices::validate_layout and against the valve
/// frame's kMaxValves slots. The message starts "scenario '<source>':
/// plant.thrusters: " and keeps validate_layout's (thruster number, value).
devices::ThrusterLayout thruster_layout(const config::Scenario& scenario);

/// The true body of agent i on the table: mass and inertia from
/// agents[i].plant where given, else the agent's (the controller's model);
/// RK4 sub-steps from plant.substeps.
devices::TableParameters table_parameters(const config::Scenario& scenario, int agent,
                                          const devices::ThrusterLayout& layout);

/// plant.disturbance for agent i, seeded with agent_seed(disturbance.seed, i)
/// so that every ABS has its own reproducible stream.
devices::TableDisturbance table_disturbance(const config::Scenario& scenario, int agent);

/// plant.vicon's noise for agent i, seeded with agent_seed(vicon.seed, i).
devices::MeasurementNoise vicon_noise(const config::Scenario& scenario, int agent);

/// Capture instants per control step: the motion-capture clock is slaved to
/// the step (frames at kT + jT/n, j = 0..n-1), n = max(1, round(T * rate)),
/// so a frame always falls on the step boundary. The effective rate is n / T.
int frames_per_step(const config::Scenario& scenario);

/// Every agent of the scenario as a board of one actuator gateway (the
/// in-process simulation drives them all from one core).
std::vector<GatewayAgent> gateway_agents(const config::Scenario& scenario,
                                         const devices::ThrusterLayout& layout);

/// T, devices.fail_safe_steps, and room for every command in flight: the
/// largest actuator delay a plus one commands wait at most in lockstep.
ActuatorGatewayOptions gateway_options(const config::Scenario& scenario);

std::vector<SensorAgent> sensor_agents(const config::Scenario& scenario);

/// T and the capture rate frames_per_step / T.
SensorGatewayOptions sensor_options(const config::Scenario& scenario);

/// A per-agent seed: SplitMix64 of seed + (agent + 1) * golden ratio, so
/// neighbouring seeds and agents give unrelated streams.
std::uint64_t agent_seed(std::uint64_t seed, int agent);

}  // namespace smcpc::runtime
