# Unit tests of smcpc_devices' physics: thrusters, allocation, valve pulses,
# table motion and the VICON model.
add_executable(devices_physics_tests
  allocation_test.cpp
  measurement_test.cpp
  no_heap_test.cpp
  pulses_test.cpp
  table_test.cpp
  thrusters_test.cpp)
# no_heap_test.cpp counts every global operator new (smcpc_counting_new).
target_link_libraries(devices_physics_tests PRIVATE smcpc_devices smcpc_counting_new
                                                    GTest::gtest_main smcpc_warnings)
gtest_discover_tests(devices_physics_tests PROPERTIES LABELS devices DISCOVERY_TIMEOUT 60)
