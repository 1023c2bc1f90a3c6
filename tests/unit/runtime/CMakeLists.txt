# lib/runtime's process-level pieces: the topology of a distributed run and
# the queued bus the daemons step on (label unit).
add_executable(runtime_tests controller_component_test.cpp impairment_test.cpp queued_bus_test.cpp
                             clock_offset_test.cpp step_arrivals_test.cpp
                             topology_test.cpp)
target_link_libraries(runtime_tests PRIVATE smcpc_runtime smcpc_transport_inprocess smcpc_config
                                            GTest::gtest_main smcpc_warnings)
target_compile_definitions(runtime_tests PRIVATE SMCPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(runtime_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
