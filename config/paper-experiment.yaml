# The paper's formation experiment (section 5.3): three ABSs in an equilateral
# triangle of 1.5 m side fly along x at -7 mm/s (eqs 50-52) until Table 2's
# targets are reached at t = 430 s, then hover. Parameters: Table 1 (mass,
# inertia), Table 3 (q, c, eps), W_ij and W_i as printed, a = s = 1, every
# c_ij = 3 (d = n = 3: abs1 and abs2 share cloud-a, abs3 is on cloud-b).
name: paper-experiment
timing: {sample_time: 0.2, duration: 480, clock: lockstep}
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
  observer: {kind: kalman, process_noise: [0.02, 0.02, 0.002], measurement_noise: [0.001, 0.001, 0.002]}
  prediction: true
  cooperation: true
  saturation: false
agents:
  - name: abs1
    mass: 19.5
    inertia: 0.198
    sensor_delay: 1
    actuator_delay: 1
    initial: {x: 0.7, y: 2.0, phi: 0.0942477796076938}    # 0.03 pi
    reference:
      x: {ramp: {start: 0.8, rate: -0.007, until: 430}}
      y: {constant: 1.25}
      phi: {constant: 0}
    neighbors: [abs2, abs3]
  - name: abs2
    mass: 19.4
    inertia: 0.195
    sensor_delay: 1
    actuator_delay: 1
    initial: {x: 1.85, y: 1.1, phi: 0.0942477796076938}   # 0.03 pi
    reference:
      x: {ramp: {start: 2.1, rate: -0.007, until: 430}}
      y: {constant: 0.5}
      phi: {constant: 0}
    neighbors: [abs1, abs3]
  - name: abs3
    mass: 19.0
    inertia: 0.210
    sensor_delay: 1
    actuator_delay: 1
    initial: {x: 2.0, y: 2.65, phi: 0.15707963267948966}  # 0.05 pi
    reference:
      x: {ramp: {start: 2.1, rate: -0.007, until: 430}}
      y: {constant: 2.0}
      phi: {constant: 0}
    neighbors: [abs1, abs2]
