# lib/runtime: components written against the publish/subscribe contract
# (bus.hpp), delay lines, the lockstep schedule, recording and metrics, and
# the device cores (actuator gateway, sensor gateway, table plant; the ideal
# actuator gateway and discrete plant of plant.model: discrete) that the
# device executables and `smcpc simulate` (plant.model: table) host.
add_library(smcpc_runtime STATIC
  src/actuator_component.cpp
  src/actuator_gateway_core.cpp
  src/agent_plan.cpp
  src/clock_offset.cpp
  src/command_hold.cpp
  src/command_links.cpp
  src/controller_component.cpp
  src/device_config.cpp
  src/discrete_plant.cpp
  src/discrete_plant_core.cpp
  src/ideal_gateway_core.cpp
  src/impairment.cpp
  src/in_process_devices.cpp
  src/json_writer.cpp
  src/lockstep_simulation.cpp
  src/metrics.cpp
  src/queued_bus.cpp
  src/step_arrivals.cpp
  src/sensor_gateway_core.cpp
  src/table_plant_core.cpp
  src/topology.cpp
  src/trajectory.cpp)
target_include_directories(smcpc_runtime PUBLIC include)
target_link_libraries(smcpc_runtime
  PUBLIC smcpc_bus smcpc_control smcpc_config smcpc_devices smcpc_device_protocol
  PRIVATE spdlog::spdlog smcpc_warnings)
