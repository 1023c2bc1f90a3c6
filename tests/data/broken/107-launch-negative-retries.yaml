# expect: 10:47: expected an integer in 0..1000
name: broken
timing: {sample_time: 0.2, duration: 10, clock: realtime}
clouds:
  - {name: cloud-a, intra_delay: 1, agents: [abs1]}
agents:
  - {name: abs1, mass: 19.5, inertia: 0.198, sensor_delay: 1, actuator_delay: 1}
launch:
  restart:
    cloud-node: {policy: on-failure, retries: -2, backoff: 0.5}
