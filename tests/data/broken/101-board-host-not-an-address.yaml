# expect: 11:19: expected an IPv4 address as a dotted quad
name: broken
timing: {sample_time: 0.2, duration: 10}
clouds:
  - {name: cloud-a, intra_delay: 1, agents: [abs1]}
agents:
  - name: abs1
    mass: 19.5
    inertia: 0.198
    sensor_delay: 1
    board: {host: board-1.local, port: 8899}
    actuator_delay: 1
