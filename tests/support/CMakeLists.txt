# Shared test support. smcpc_counting_new replaces the global operator new of
# the binary that links it (an OBJECT library: the replacement must be linked
# in, not pulled from an archive only when referenced).
add_library(smcpc_counting_new OBJECT counting_new.cpp)
target_include_directories(smcpc_counting_new PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The replacement pair is malloc/free underneath, which GCC takes for a
# mismatch once it inlines them.
target_compile_options(smcpc_counting_new PRIVATE -Wno-mismatched-new-delete)
target_link_libraries(smcpc_counting_new PRIVATE smcpc_warnings)
