# lib/transport: the bus contract's backends. `inprocess` always; `fastdds`
# and `cyclonedds` when their Debian packages are present (tools/install-deps
# installs both). Vendor headers and generated types stay inside their
# backend's directory.
add_subdirectory(common)
add_subdirectory(inprocess)

find_package(fastrtps QUIET)
find_package(fastcdr QUIET)
find_program(SMCPC_FASTDDSGEN fastddsgen)
if(fastrtps_FOUND AND fastcdr_FOUND AND SMCPC_FASTDDSGEN)
  add_subdirectory(fastdds)
  set(SMCPC_HAVE_FASTDDS ON CACHE INTERNAL "")
else()
  message(STATUS "smcpc: Fast DDS backend not built (libfastrtps-dev, fastddsgen missing)")
  set(SMCPC_HAVE_FASTDDS OFF CACHE INTERNAL "")
endif()

find_package(CycloneDDS QUIET)
if(CycloneDDS_FOUND)
  add_subdirectory(cyclonedds)
  set(SMCPC_HAVE_CYCLONEDDS ON CACHE INTERNAL "")
else()
  message(STATUS "smcpc: Cyclone DDS backend not built (cyclonedds-dev missing)")
  set(SMCPC_HAVE_CYCLONEDDS OFF CACHE INTERNAL "")
endif()

add_subdirectory(factory)
