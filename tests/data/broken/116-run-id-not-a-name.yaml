# expect: 3:21: transport.run_id: expected a name of only letters, digits, '-' and '_'
name: broken
transport: {run_id: "run*7"}
timing: {sample_time: 0.2, duration: 10}
clouds:
  - {name: cloud-a, intra_delay: 1, agents: [abs1, abs2]}
agents:
  - {name: abs1, mass: 19.5, inertia: 0.198, sensor_delay: 1, actuator_delay: 1, neighbors: [abs2]}
  - {name: abs2, mass: 19.4, inertia: 0.195, sensor_delay: 1, actuator_delay: 1, neighbors: [abs1]}
