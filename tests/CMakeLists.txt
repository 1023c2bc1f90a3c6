include(GoogleTest)

add_subdirectory(support)

# Unit tests (label `unit`), next to each library's subject.
add_subdirectory(unit/bus)
add_subdirectory(unit/control)
add_subdirectory(unit/runtime)
add_subdirectory(unit/security)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/config/CMakeLists.txt)
  add_subdirectory(unit/config)
endif()

# In-process integration tests (label `integration`).
add_subdirectory(integration)

# Device tests (label `devices`), and the frame parsers' fuzz targets
# replayed over their seed corpus (libFuzzer itself: tools/fuzz).
add_subdirectory(devices)
add_subdirectory(fuzz)

# Transport tests (label `transport`).
add_subdirectory(transport)

# Process supervisor of `smcpc launch` (label `launch`).
add_subdirectory(launch)

# `smcpc launch` end to end, real processes over DDS and UDP (label `e2e`).
add_subdirectory(e2e)

if(SMCPC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The repository as a whole: layering and docs (label `repo`).
add_subdirectory(repo)
