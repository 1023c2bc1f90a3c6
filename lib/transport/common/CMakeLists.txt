# Vendor-neutral parts of the DDS transport: topic names, QoS policy, sample
# validation and drop counting, the DdsBus base every backend derives from,
# and the shipped loopback configurations.
file(READ ${PROJECT_SOURCE_DIR}/config/dds/fastdds-loopback.xml SMCPC_FASTDDS_XML)
file(READ ${PROJECT_SOURCE_DIR}/config/dds/cyclonedds-loopback.xml SMCPC_CYCLONEDDS_XML)
configure_file(loopback_configs.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/loopback_configs.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/config/dds/fastdds-loopback.xml
             ${PROJECT_SOURCE_DIR}/config/dds/cyclonedds-loopback.xml)

add_library(smcpc_transport_common STATIC
  src/dds_bus.cpp
  src/sample_checks.cpp
  src/network_profiles.cpp
  src/topics.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/loopback_configs.cpp)
target_include_directories(smcpc_transport_common PUBLIC include)
target_link_libraries(smcpc_transport_common PUBLIC smcpc_bus spdlog::spdlog PRIVATE smcpc_warnings)
