# lib/config: the scenario file. YAML in, a validated Scenario out; every
# problem is reported with its position in the file or --set override.
add_library(smcpc_config STATIC
  src/diagnostics.cpp
  src/load.cpp
  src/overrides.cpp
  src/parse.cpp
  src/parse_launch.cpp
  src/reader.cpp
  src/scenario.cpp
  src/suggest.cpp
  src/validate.cpp)
target_include_directories(smcpc_config PUBLIC include)
target_link_libraries(smcpc_config PUBLIC smcpc_control yaml-cpp PRIVATE smcpc_warnings)
