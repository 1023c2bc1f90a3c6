# The device side at run time: the UDP socket and links (acks, resends), the
# gateway and plant cores (valve and wrench frames), the closed loops over
# real UDP on 127.0.0.1 and over frames in process, and `smcpc simulate` with
# plant.model: table.
add_executable(devices_runtime_tests
  actuator_gateway_test.cpp
  closed_loop_udp_test.cpp
  discrete_devices_test.cpp
  frame_link_test.cpp
  frame_mac_test.cpp
  sensor_gateway_test.cpp
  simulate_table_test.cpp
  table_plant_core_test.cpp
  udp_socket_test.cpp)
target_link_libraries(devices_runtime_tests
  PRIVATE smcpc_runtime smcpc_device_udp smcpc_transport_inprocess spdlog::spdlog
          GTest::gtest_main smcpc_warnings)
target_compile_definitions(devices_runtime_tests PRIVATE SMCPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(devices_runtime_tests PROPERTIES LABELS devices TIMEOUT 300
                     DISCOVERY_TIMEOUT 60)
