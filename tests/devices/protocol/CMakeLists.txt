# The device datagram protocol: CRC-32, encoders, parsers, the receiver.
add_executable(devices_protocol_tests
  crc32_test.cpp
  frame_corpus_test.cpp
  frame_encode_test.cpp
  frame_receiver_test.cpp
  frame_reject_test.cpp)
# spdlog directly: the logging test installs its own sink.
target_link_libraries(devices_protocol_tests
  PRIVATE smcpc_device_protocol spdlog::spdlog GTest::gtest_main smcpc_warnings)
# The fuzz seeds double as test data (they come from an independent encoder).
target_compile_definitions(devices_protocol_tests PRIVATE
  SMCPC_PARSE_FRAME_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/../../fuzz/corpus/fuzz_parse_frame")
gtest_discover_tests(devices_protocol_tests PROPERTIES LABELS devices DISCOVERY_TIMEOUT 60)
