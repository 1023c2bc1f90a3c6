include(GoogleTest)

# Unit tests (label `unit`), next to each library's subject.
add_subdirectory(unit/control)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/config/CMakeLists.txt)
  add_subdirectory(unit/config)
endif()

# In-process integration tests (label `integration`).
add_subdirectory(integration)

# Transport tests (label `transport`).
add_subdirectory(transport)

if(SMCPC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
