# The paper's three ABSs (section 5.3, as config/paper-experiment.yaml) on the
# simulated air-bearing table, for the device executables: every valve a
# pulse, VICON at 100 Hz, the processes talking over Cyclone DDS and UDP on
# loopback. Run the devices of one table (each in its own terminal, or let
# `smcpc launch` do it once it exists), with one --epoch for all of them:
#
#   E=$(( $(date +%s) + 3 ))
#   build/bin/smcpc-plant            --config config/devices-example.yaml --epoch $E
#   build/bin/smcpc-sensor-gateway   --config config/devices-example.yaml --epoch $E
#   build/bin/smcpc-actuator-gateway --config config/devices-example.yaml --epoch $E \
#       --agent abs1 --agent abs2 --agent abs3
#
# `smcpc simulate config/devices-example.yaml --out DIR` runs the same device
# models in one process.
name: devices-example
timing: {sample_time: 0.2, duration: 480, clock: realtime}
transport: {vendor: cyclonedds, domain_id: 7}
plant:
  model: table
  vicon: {rate: 100}
devices:
  plant: {host: 127.0.0.1, port: 47100}
  sensor_gateway: {host: 127.0.0.1, port: 47101}
  fail_safe_steps: 3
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
