# What every executable under services/ shares: daemon arguments, stop
# signals, loading the scenario with diagnostics.
add_library(smcpc_service STATIC daemon_args.cpp scenario_loading.cpp stop_signal.cpp)
target_include_directories(smcpc_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smcpc_service PUBLIC smcpc_config PRIVATE smcpc_warnings)

# The device executables' shared parts (DDS bus, step clock, --stats).
add_library(smcpc_device_service STATIC device_service.cpp link_latency.cpp lockstep_wait.cpp run_member.cpp
                                        run_outputs.cpp)
target_include_directories(smcpc_device_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smcpc_device_service PUBLIC smcpc_service smcpc_runtime smcpc_device_udp
                                           smcpc_transport PRIVATE spdlog::spdlog smcpc_warnings)
