# lib/config: the scenario file. YAML in, a validated Scenario out; every
# problem is reported with its position in the file or --set override. Every
# key is declared once in include/smcpc/config/schema_table.hpp.
add_library(smcpc_config STATIC
  src/diagnostics.cpp
  src/load.cpp
  src/overrides.cpp
  src/parse.cpp
  src/parse_devices.cpp
  src/parse_launch.cpp
  src/parse_network.cpp
  src/parse_plant.cpp
  src/parse_reference.cpp
  src/reader.cpp
  src/reader_schema.cpp
  src/scenario.cpp
  src/schema.cpp
  src/schema_json.cpp
  src/schema_markdown.cpp
  src/schema_text.cpp
  src/suggest.cpp
  src/validate.cpp)
target_include_directories(smcpc_config PUBLIC include)
target_link_libraries(smcpc_config PUBLIC smcpc_bus smcpc_control yaml-cpp PRIVATE smcpc_warnings)
