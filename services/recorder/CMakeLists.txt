# smcpc-recorder: trajectory.csv and summary.json of a distributed run.
add_executable(smcpc-recorder main.cpp)
target_link_libraries(smcpc-recorder PRIVATE smcpc_device_service spdlog::spdlog smcpc_warnings)
