# expect: 23:28: plant.vicon.seed: expected a non-negative integer (at most 18446744073709551615), got '-3'
name: broken
timing: {sample_time: 0.2, duration: 10}
clouds:
  - {name: cloud-a, intra_delay: 1, agents: [abs1]}
  - {name: cloud-b, intra_delay: 1, agents: [abs2]}
links:
  - {clouds: [cloud-a, cloud-b], delay: 2}
agents:
  - name: abs1
    mass: 19.5
    inertia: 0.198
    sensor_delay: 1
    actuator_delay: 1
    neighbors: [abs2]
  - name: abs2
    mass: 19.4
    inertia: 0.195
    sensor_delay: 1
    actuator_delay: 1
    neighbors: [abs1]
plant:
  vicon: {rate: 100, seed: -3}
