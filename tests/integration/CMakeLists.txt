# In-process integration tests (label `integration`).
add_executable(integration_tests impaired_simulation_test.cpp simulation_test.cpp)
target_link_libraries(integration_tests PRIVATE smcpc_runtime smcpc_transport_inprocess
                                                GTest::gtest_main smcpc_warnings)
target_compile_definitions(integration_tests PRIVATE SMCPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(integration_tests PROPERTIES LABELS integration DISCOVERY_TIMEOUT 60)

add_test(NAME cli_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py $<TARGET_FILE:smcpc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
set_tests_properties(cli_test PROPERTIES LABELS integration TIMEOUT 600)
