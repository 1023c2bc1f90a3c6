# smcpc-actuator-gateway: the USR-C322 stand-in (commands in, valve frames out).
add_executable(smcpc-actuator-gateway main.cpp)
target_link_libraries(smcpc-actuator-gateway PRIVATE smcpc_device_service spdlog::spdlog
                                                     smcpc_warnings)
