# expect: 9:31: expected never: restarts need timing.clock: realtime
name: broken
timing: {sample_time: 0.2, duration: 10, clock: lockstep}
clouds:
  - {name: cloud-a, intra_delay: 1, agents: [abs1]}
agents:
  - {name: abs1, mass: 19.5, inertia: 0.198, sensor_delay: 1, actuator_delay: 1}
launch:
  restart: {actuator-gateway: on-failure}
