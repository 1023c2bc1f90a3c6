# smcpc-plant: the air-bearing table (physics, valve boards, VICON cameras).
add_executable(smcpc-plant main.cpp)
target_link_libraries(smcpc-plant PRIVATE smcpc_device_service spdlog::spdlog smcpc_warnings)
