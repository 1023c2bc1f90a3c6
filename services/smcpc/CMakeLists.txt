# The `smcpc` command-line interface.
add_executable(smcpc
  cli_args.cpp
  explain.cpp
  launch.cpp
  load_scenario.cpp
  main.cpp
  other_runs.cpp
  schema.cpp
  security_init.cpp
  simulate.cpp)
target_link_libraries(smcpc PRIVATE smcpc_service smcpc_device_service smcpc_launch_plan smcpc_supervisor smcpc_transport smcpc_runtime smcpc_transport_inprocess smcpc_config smcpc_security
                                    spdlog::spdlog smcpc_warnings)
