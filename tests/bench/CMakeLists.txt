# Benchmarks (Google Benchmark): built, never run by ctest.
find_package(benchmark REQUIRED)

add_executable(controller_bench controller_bench.cpp)
target_link_libraries(controller_bench PRIVATE smcpc_control benchmark::benchmark smcpc_warnings)

add_executable(simulate_bench simulate_bench.cpp)
target_link_libraries(simulate_bench PRIVATE smcpc_runtime smcpc_transport_inprocess
                                             benchmark::benchmark smcpc_warnings)
target_compile_definitions(simulate_bench PRIVATE SMCPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(transport_pingpong transport_pingpong.cpp)
target_link_libraries(transport_pingpong PRIVATE smcpc_transport smcpc_warnings)
target_include_directories(transport_pingpong PRIVATE ${PROJECT_SOURCE_DIR}/tools/fastdds-pingpong)
