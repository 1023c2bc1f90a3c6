# smcpc_device_protocol: the UDP datagram formats the gateways, the plant and
# the real devices share (docs/protocol.md), CRC-32, the parsers and the
# receiver filter. No sockets, threads or DDS, so the clang + libFuzzer build
# (tests/fuzz) can include this file on its own; paths are therefore relative
# to this file, not to the including directory.
add_library(smcpc_device_protocol STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/crc32.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/frame_encode.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/frame_parse.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/frame_receiver.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/frames.cpp)
target_include_directories(smcpc_device_protocol PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_compile_features(smcpc_device_protocol PUBLIC cxx_std_20)
# Only frame_receiver.cpp logs; the headers do not include spdlog.
target_link_libraries(smcpc_device_protocol PRIVATE spdlog::spdlog)
# The fuzz build is a project of its own and has no smcpc_warnings.
if(TARGET smcpc_warnings)
  target_link_libraries(smcpc_device_protocol PRIVATE smcpc_warnings)
endif()
