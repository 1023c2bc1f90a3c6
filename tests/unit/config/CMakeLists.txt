# lib/config's tests: the shipped scenarios, the broken-file corpus in
# tests/data/broken (one defect per file, the expected diagnostic on its first
# line), --set overrides, the per-agent controller merge, the name rules, and
# the schema table (its JSON, the parser's key lists, docs/configuration.md).
add_executable(config_tests
  broken_corpus_test.cpp
  load_test.cpp
  network_test.cpp
  names_test.cpp
  overrides_test.cpp
  schema_doc_test.cpp
  schema_test.cpp)
target_link_libraries(config_tests PRIVATE smcpc_config GTest::gtest_main smcpc_warnings)
target_compile_definitions(config_tests PRIVATE
  SMCPC_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  SMCPC_BROKEN_DIR="${PROJECT_SOURCE_DIR}/tests/data/broken"
  SMCPC_CONFIG_DOC="${PROJECT_SOURCE_DIR}/docs/configuration.md")
include(GoogleTest)
gtest_discover_tests(config_tests PROPERTIES LABELS unit)

# Rewrites the generated part of docs/configuration.md from the schema table:
#   cmake --build <build dir> --target update-config-doc
add_executable(update_config_doc update_config_doc.cpp)
target_link_libraries(update_config_doc PRIVATE smcpc_config smcpc_warnings)
target_compile_definitions(update_config_doc PRIVATE
  SMCPC_CONFIG_DOC="${PROJECT_SOURCE_DIR}/docs/configuration.md")
add_custom_target(update-config-doc
  COMMAND update_config_doc "${PROJECT_SOURCE_DIR}/docs/configuration.md"
  COMMENT "Regenerating docs/configuration.md from lib/config's schema table"
  VERBATIM)
