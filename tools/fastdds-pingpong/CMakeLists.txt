# The raw Fast DDS ping-pong baseline of tools/bench-transport.
add_executable(fastdds_raw_pingpong raw_pingpong.cpp)
target_link_libraries(fastdds_raw_pingpong PRIVATE smcpc_fastdds_types)
target_include_directories(fastdds_raw_pingpong PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
