# lib/devices: the hardware side of the table. Two libraries so that the
# fuzz build (clang, libFuzzer) compiles only the frame parsers:
#   smcpc_devices          thrusters, allocation, valve pulses, table physics
#   smcpc_device_protocol  the UDP frame formats, CRC-32 and their parsers
foreach(part physics protocol)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
  endif()
endforeach()
