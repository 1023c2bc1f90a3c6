# lib/security's directory writer (label `unit`): the files checked with
# libcrypto itself, as the DDS vendors read them; no vendor is started.
add_executable(security_tests security_dir_test.cpp)
target_link_libraries(security_tests PRIVATE smcpc_security GTest::gtest_main smcpc_warnings
                                             OpenSSL::Crypto)
gtest_discover_tests(security_tests PROPERTIES LABELS unit TIMEOUT 60 DISCOVERY_TIMEOUT 60)

# What a secure run grants, its opaque names, the files a process needs and
# the device key file (services/common), on the paper's scenario.
add_executable(security_plan_tests security_plan_test.cpp)
target_link_libraries(security_plan_tests PRIVATE smcpc_device_service GTest::gtest_main
                                                  smcpc_warnings)
target_compile_definitions(security_plan_tests PRIVATE SMCPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(security_plan_tests PROPERTIES LABELS unit TIMEOUT 60 DISCOVERY_TIMEOUT 60)
