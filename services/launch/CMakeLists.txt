# The process supervisor of `smcpc launch` (Linux): spawning children that
# die with the launcher, their logs, restart policies, ordered shutdown.
add_library(smcpc_supervisor STATIC
  child_log.cpp
  child_spec.cpp
  shm_leftovers.cpp
  spawn.cpp
  supervisor.cpp)
target_include_directories(smcpc_supervisor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smcpc_supervisor PRIVATE smcpc_warnings)
