# smcpc_devices: the physics of the table's hardware. Thrusters, allocation,
# valve pulses, rigid-body motion and the VICON model; Eigen and the standard
# library only (no I/O, no threads, no sockets).
add_library(smcpc_devices STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src/allocation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/bounded_simplex.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/measurement.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/pulses.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/table.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/thrusters.cpp)
target_include_directories(smcpc_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smcpc_devices PUBLIC smcpc_control PRIVATE smcpc_warnings)
