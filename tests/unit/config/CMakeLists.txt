# lib/config's tests: the shipped scenarios, the broken-file corpus in
# tests/data/broken (one defect per file, the expected diagnostic on its first
# line), --set overrides and the per-agent controller merge.
add_executable(config_tests
  broken_corpus_test.cpp
  load_test.cpp
  overrides_test.cpp)
target_link_libraries(config_tests PRIVATE smcpc_config GTest::gtest_main smcpc_warnings)
target_compile_definitions(config_tests PRIVATE
  SMCPC_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  SMCPC_BROKEN_DIR="${PROJECT_SOURCE_DIR}/tests/data/broken")
include(GoogleTest)
gtest_discover_tests(config_tests PROPERTIES LABELS unit)
