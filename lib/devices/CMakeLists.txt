# lib/devices: the hardware side of the table. Separate libraries so that the
# fuzz build (clang, libFuzzer) compiles only the frame parsers:
#   smcpc_devices          thrusters, allocation, valve pulses, table physics
#   smcpc_device_protocol  the UDP frame formats, CRC-32 and their parsers
#   smcpc_device_udp       UDP sockets, acks and resends (the device links)
foreach(part physics protocol udp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
  endif()
endforeach()
