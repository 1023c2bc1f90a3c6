# Fuzz targets for the device datagram protocol (lib/devices, protocol
# part). Built one of two ways:
#
#  (a) inside the main build (tests/CMakeLists.txt adds this directory):
#      each target is linked with replay_main.cpp instead of libFuzzer and
#      ctest runs it over its committed corpus plus a fixed number of seeded
#      mutations, under the build's sanitizers;
#  (b) as a project of its own, for clang + libFuzzer (tools/fuzz does this):
#        cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
#      compiling only the protocol sources, with ASan and UBSan.
set(_smcpc_fuzz_targets fuzz_parse_frame fuzz_frame_receiver)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  # ---- (b) libFuzzer -------------------------------------------------------
  cmake_minimum_required(VERSION 3.25)
  project(smcpc_fuzz LANGUAGES C CXX)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "tests/fuzz as a project of its own needs clang for libFuzzer; "
                        "CMAKE_CXX_COMPILER is '${CMAKE_CXX_COMPILER}' (${CMAKE_CXX_COMPILER_ID}). "
                        "Pass -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang, or use tools/fuzz.")
  endif()
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  find_package(spdlog REQUIRED)

  # Coverage instrumentation and sanitizers for everything compiled here
  # (the protocol library included); UBSan findings abort, so that libFuzzer
  # keeps the input.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../../lib/devices/protocol.cmake)
  # No smcpc_warnings here; clang's own view of the same warnings, reported
  # but not fatal, since this build exists to find crashes.
  set(_smcpc_fuzz_warnings -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast)
  target_compile_options(smcpc_device_protocol PRIVATE ${_smcpc_fuzz_warnings})

  foreach(t ${_smcpc_fuzz_targets})
    add_executable(${t} ${t}.cpp)
    target_link_libraries(${t} PRIVATE smcpc_device_protocol spdlog::spdlog)
    target_compile_options(${t} PRIVATE ${_smcpc_fuzz_warnings})
    target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
  return()
endif()

# ---- (a) replay under ctest ------------------------------------------------
foreach(t ${_smcpc_fuzz_targets})
  add_executable(${t}_replay ${t}.cpp replay_main.cpp)
  target_link_libraries(${t}_replay PRIVATE smcpc_device_protocol spdlog::spdlog smcpc_warnings)
  add_test(NAME ProtocolFuzzReplay.${t}
           COMMAND ${t}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} 20000 1)
  set_tests_properties(ProtocolFuzzReplay.${t} PROPERTIES LABELS devices TIMEOUT 300)
endforeach()

# The committed corpus is what make_corpus.py writes, byte for byte.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME ProtocolFuzzCorpus.up_to_date
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.py --check)
  set_tests_properties(ProtocolFuzzCorpus.up_to_date PROPERTIES LABELS devices TIMEOUT 60)
endif()
