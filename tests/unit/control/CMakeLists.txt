add_executable(control_tests
  closed_loop_test.cpp
  controller_test.cpp
  model_test.cpp
  observer_history_test.cpp
  predictor_test.cpp)
target_link_libraries(control_tests PRIVATE smcpc_control GTest::gtest_main smcpc_warnings)
gtest_discover_tests(control_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Its own binary: it replaces the global operator new to count allocations.
add_executable(control_allocation_tests allocation_test.cpp)
target_link_libraries(control_allocation_tests PRIVATE smcpc_control smcpc_counting_new
                                                       GTest::gtest_main smcpc_warnings)
gtest_discover_tests(control_allocation_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
