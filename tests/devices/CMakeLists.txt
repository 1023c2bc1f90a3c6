# Device tests (label `devices`).
foreach(part physics protocol runtime)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# The executables: command lines, and robustness of the running processes.
include(${CMAKE_CURRENT_SOURCE_DIR}/process_tests.cmake)
