# expect: 25:29: agent 'abs2' is on two actuator gateways, actuator gateway 'gw-a' (line 24) and actuator gateway 'gw-b'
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
devices:
  actuator_gateways:
    - {name: gw-a, agents: [abs1, abs2]}
    - {name: gw-b, agents: [abs2]}
