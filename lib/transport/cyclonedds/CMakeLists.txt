# The Cyclone DDS backend of the bus contract (C API: Debian ships no Cyclone
# C++ binding). idlc writes its C into this directory's binary dir, away
# from fastddsgen's headers of the same names.
file(GLOB SMCPC_IDL_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/*.idl)
idlc_generate(TARGET smcpc_cyclonedds_idl FILES ${SMCPC_IDL_FILES} DEFAULT_EXTENSIBILITY final)

# idlc_generate makes an INTERFACE library whose sources would be compiled into
# every consumer; compile the generated C99 exactly once instead, as C and
# without our warning flags (it is not our code).
get_target_property(SMCPC_CYCLONEDDS_GEN smcpc_cyclonedds_idl INTERFACE_SOURCES)
list(FILTER SMCPC_CYCLONEDDS_GEN INCLUDE REGEX "\\.c$")
add_library(smcpc_cyclonedds_types STATIC ${SMCPC_CYCLONEDDS_GEN})
add_dependencies(smcpc_cyclonedds_types smcpc_cyclonedds_idl_generate)
target_include_directories(smcpc_cyclonedds_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(smcpc_cyclonedds_types PUBLIC CycloneDDS::ddsc)

add_library(smcpc_transport_cyclonedds STATIC
  src/conversions.cpp
  src/cyclonedds_bus.cpp
  src/handshake_failures.cpp
  src/participant.cpp
  src/qos.cpp
  src/readers.cpp)
target_include_directories(smcpc_transport_cyclonedds PUBLIC include PRIVATE src)
target_link_libraries(smcpc_transport_cyclonedds
  PUBLIC smcpc_transport_common
  PRIVATE smcpc_cyclonedds_types CycloneDDS::ddsc smcpc_warnings)
