# The paper's simulation test (section 5.2): the three ABSs of Table 1 get the
# same reference, a unit step in x and y at t = 0 (attitude held at 0), from
# Table 2's start poses. Controller and delays as in the experiment.
name: paper-simulation
timing: {sample_time: 0.2, duration: 60, clock: lockstep}
transport: {vendor: inprocess, domain_id: 0}
clouds:
  - {name: cloud-a, intra_delay: 3, agents: [abs1, abs2]}
  - {name: cloud-b, intra_delay: 3, agents: [abs3]}
links:
  - {clouds: [cloud-a, cloud-b], delay: 3}
controller:
  q: [0.02, 0.02, 0.3]
  c: [0.15, 0.15, 0.2]
  eps: [0.005, 0.005, 0.01]
  zeta: auto
  horizon: {Nu: 2, Ny: 3}
  W_neighbor: [30, 20, 0.2]
  W_self: [1, 1, 1]
agents:
  - name: abs1
    mass: 19.5
    inertia: 0.198
    sensor_delay: 1
    actuator_delay: 1
    initial: {x: 0.7, y: 2.0, phi: 0.0942477796076938}
    reference:
      x: {step: {before: 0, after: 1, at: 0}}
      y: {step: {before: 0, after: 1, at: 0}}
      phi: {constant: 0}
    neighbors: [abs2, abs3]
  - name: abs2
    mass: 19.4
    inertia: 0.195
    sensor_delay: 1
    actuator_delay: 1
    initial: {x: 1.85, y: 1.1, phi: 0.0942477796076938}
    reference:
      x: {step: {before: 0, after: 1, at: 0}}
      y: {step: {before: 0, after: 1, at: 0}}
      phi: {constant: 0}
    neighbors: [abs1, abs3]
  - name: abs3
    mass: 19.0
    inertia: 0.210
    sensor_delay: 1
    actuator_delay: 1
    initial: {x: 2.0, y: 2.65, phi: 0.15707963267948966}
    reference:
      x: {step: {before: 0, after: 1, at: 0}}
      y: {step: {before: 0, after: 1, at: 0}}
      phi: {constant: 0}
    neighbors: [abs1, abs2]
