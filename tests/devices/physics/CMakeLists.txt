# Unit tests of smcpc_devices' physics: thrusters, allocation, valve pulses,
# table motion and the VICON model.
add_executable(devices_physics_tests
  allocation_test.cpp
  measurement_test.cpp
  no_heap_test.cpp
  pulses_test.cpp
  table_test.cpp
  thrusters_test.cpp)
target_link_libraries(devices_physics_tests PRIVATE smcpc_devices GTest::gtest_main smcpc_warnings)
# no_heap_test.cpp replaces the global operator new/delete (malloc/free
# underneath), which GCC takes for a mismatch once it inlines them.
target_compile_options(devices_physics_tests PRIVATE -Wno-mismatched-new-delete)
gtest_discover_tests(devices_physics_tests PROPERTIES LABELS devices DISCOVERY_TIMEOUT 60)
