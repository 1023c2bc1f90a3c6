# smcpc_device_udp: the device links on IPv4 UDP. A RAII socket with bounded
# waits, the lockstep resend bookkeeping and one end of a link (socket +
# receiver filter + resends), with the frames' HMACs when keyed (OpenSSL's
# libcrypto). POSIX sockets; not part of the fuzz build.
find_package(OpenSSL 3 REQUIRED)
add_library(smcpc_device_udp STATIC
  ${CMAKE_CURRENT_LIST_DIR}/src/frame_link.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/frame_mac.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/reliable_sender.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/udp_socket.cpp)
target_include_directories(smcpc_device_udp PUBLIC ${CMAKE_CURRENT_LIST_DIR}/include)
target_link_libraries(smcpc_device_udp PUBLIC smcpc_device_protocol
                                       PRIVATE spdlog::spdlog OpenSSL::Crypto smcpc_warnings)
