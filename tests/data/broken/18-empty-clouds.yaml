# expect: 4:9: expected a non-empty list of clouds
name: broken
timing: {sample_time: 0.2, duration: 10}
clouds: []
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
