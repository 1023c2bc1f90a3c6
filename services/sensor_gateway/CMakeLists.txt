# smcpc-sensor-gateway: the VICON stand-in (pose frames in, pose samples out).
add_executable(smcpc-sensor-gateway main.cpp)
target_link_libraries(smcpc-sensor-gateway PRIVATE smcpc_device_service spdlog::spdlog smcpc_warnings)
