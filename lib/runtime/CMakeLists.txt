# lib/runtime: components written against the publish/subscribe contract
# (bus.hpp), delay lines, the lockstep schedule, recording and metrics.
add_library(smcpc_runtime STATIC
  src/actuator_component.cpp
  src/agent_plan.cpp
  src/controller_component.cpp
  src/discrete_plant.cpp
  src/json_writer.cpp
  src/lockstep_simulation.cpp
  src/metrics.cpp
  src/trajectory.cpp)
target_include_directories(smcpc_runtime PUBLIC include)
target_link_libraries(smcpc_runtime PUBLIC smcpc_control smcpc_config PRIVATE smcpc_warnings)
