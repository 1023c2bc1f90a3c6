# expect: 11:12: agents.abs1.board: expected a board address with both host and port
name: broken
timing: {sample_time: 0.2, duration: 10}
clouds:
  - {name: cloud-a, intra_delay: 1, agents: [abs1]}
agents:
  - name: abs1
    mass: 19.5
    inertia: 0.198
    sensor_delay: 1
    board: {host: 10.0.0.5}
    actuator_delay: 1
