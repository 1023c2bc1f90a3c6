# What every executable under services/ shares: command lines (CLI11),
# daemon arguments, stop signals, loading the scenario with diagnostics.
add_library(smcpc_service STATIC command_line.cpp daemon_args.cpp scenario_loading.cpp
                                 stop_signal.cpp wall_clock.cpp)
target_include_directories(smcpc_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smcpc_service PUBLIC smcpc_config CLI11::CLI11 PRIVATE spdlog::spdlog smcpc_warnings)
target_compile_definitions(smcpc_service PRIVATE SMCPC_VERSION="${PROJECT_VERSION}")

# The device executables' shared parts (DDS bus, step clock, --stats).
add_library(smcpc_device_service STATIC daemon.cpp device_keys.cpp device_service.cpp link_latency.cpp lockstep_wait.cpp run_member.cpp
                                        run_outputs.cpp security_plan.cpp)
target_include_directories(smcpc_device_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smcpc_device_service PUBLIC smcpc_service smcpc_runtime smcpc_device_udp
                                           smcpc_transport smcpc_scenario_transport smcpc_security
                                           PRIVATE spdlog::spdlog smcpc_warnings)

# What a scenario asks of the transport (DdsOptions): above both the
# configuration and the transport, so that no backend links the YAML parser.
# With transport.security, the files of each process's slot (secure_files).
add_library(smcpc_scenario_transport STATIC dds_options.cpp lan.cpp opaque_names.cpp secure_files.cpp)
target_include_directories(smcpc_scenario_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smcpc_scenario_transport PUBLIC smcpc_config smcpc_transport_common
                                               PRIVATE smcpc_security smcpc_warnings)
