# smcpc-cloud-node: the controllers of one cloud node, over DDS.
add_executable(smcpc-cloud-node main.cpp)
target_link_libraries(smcpc-cloud-node PRIVATE smcpc_device_service spdlog::spdlog smcpc_warnings)
