# The Fast DDS backend. Types are generated from idl/ at build time by
# fastddsgen (one JVM start for every file) into this directory's binary
# dir, and compiled into their own library; nothing generated is committed.
set(SMCPC_IDL_TYPES PoseSample PredictionSample CommandSample ActuationSample TruthSample StatusSample)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(idl_files)
set(gen_sources)
foreach(type ${SMCPC_IDL_TYPES})
  list(APPEND idl_files ${PROJECT_SOURCE_DIR}/idl/${type}.idl)
  list(APPEND gen_sources ${gen}/${type}.cxx ${gen}/${type}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${gen_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
  COMMAND ${SMCPC_FASTDDSGEN} -replace -cs -d ${gen} ${idl_files}
  DEPENDS ${idl_files}
  COMMENT "fastddsgen: generating the Fast DDS topic types"
  VERBATIM)
add_library(smcpc_fastdds_types STATIC ${gen_sources})
target_include_directories(smcpc_fastdds_types SYSTEM PUBLIC ${gen})
target_link_libraries(smcpc_fastdds_types PUBLIC fastrtps fastcdr)

add_library(smcpc_transport_fastdds STATIC
  src/conversions.cpp
  src/fastdds_bus.cpp
  src/participant.cpp)
target_include_directories(smcpc_transport_fastdds PUBLIC include PRIVATE src)
target_link_libraries(smcpc_transport_fastdds PUBLIC smcpc_transport_common
                                              PRIVATE smcpc_fastdds_types smcpc_warnings)
