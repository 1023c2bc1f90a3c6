# Benchmarks (Google Benchmark): built, never run by ctest; transport_pingpong
# also serves the transport_secure_pair_* tests below.
find_package(benchmark REQUIRED)

add_executable(controller_bench controller_bench.cpp)
target_link_libraries(controller_bench PRIVATE smcpc_control benchmark::benchmark smcpc_warnings)

add_executable(simulate_bench simulate_bench.cpp)
target_link_libraries(simulate_bench PRIVATE smcpc_runtime smcpc_transport_inprocess
                                             benchmark::benchmark smcpc_warnings)
target_compile_definitions(simulate_bench PRIVATE SMCPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(transport_pingpong transport_pingpong.cpp)
target_link_libraries(transport_pingpong PRIVATE smcpc_transport smcpc_security smcpc_warnings)
target_include_directories(transport_pingpong PRIVATE ${PROJECT_SOURCE_DIR}/tools/fastdds-pingpong)

# DDS Security between two processes per vendor (label transport): the bus
# end to end with authentication, access control and encryption on.
set(_secure_domain 225)
foreach(vendor fastdds cyclonedds)
  add_test(NAME transport_secure_pair_${vendor}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/secure_pair_test.py
                   $<TARGET_FILE:transport_pingpong> ${CMAKE_CURRENT_BINARY_DIR}/secure-${vendor}
                   ${vendor} ${vendor} ${_secure_domain})
  set_tests_properties(transport_secure_pair_${vendor} PROPERTIES LABELS transport TIMEOUT 240
    ENVIRONMENT "ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=1")
  math(EXPR _secure_domain "${_secure_domain} + 1")
endforeach()
