cmake_minimum_required(VERSION 3.25)
project(smcpc VERSION 0.1.0 LANGUAGES C CXX)

# Build options. Every knob is documented in README.md ("Build options").
option(SMCPC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SMCPC_WERROR "Treat compiler warnings as errors" ON)
option(SMCPC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SMCPC_BUILD_BENCHMARKS "Build the Google Benchmark binaries (not run by ctest)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
# libcrypto: DDS Security's files (lib/security) and the device frames' HMACs.
find_package(OpenSSL 3 REQUIRED)

# Warnings apply to our targets only (through this interface library), never
# to the dependencies' headers.
add_library(smcpc_warnings INTERFACE)
target_compile_options(smcpc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                -Wnon-virtual-dtor -Wold-style-cast)
if(SMCPC_WERROR)
  target_compile_options(smcpc_warnings INTERFACE -Werror)
endif()
# GCC 12 raises false -Wrestrict / -Wmaybe-uninitialized inside libstdc++'s
# std::string at -O2/-O3 (GCC bugs 105329, 105651); they point into system
# headers, not at our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(smcpc_warnings INTERFACE -Wno-restrict -Wno-maybe-uninitialized)
endif()

if(SMCPC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(lib/bus)
add_subdirectory(lib/control)
add_subdirectory(lib/config)
add_subdirectory(lib/runtime)
add_subdirectory(lib/devices)
add_subdirectory(lib/transport)
add_subdirectory(lib/security)
add_subdirectory(services/common)
add_subdirectory(services/launch)
add_subdirectory(services/smcpc)
add_subdirectory(services/plant)
add_subdirectory(services/actuator_gateway)
add_subdirectory(services/sensor_gateway)
add_subdirectory(services/cloud_node)
add_subdirectory(services/recorder)
if(SMCPC_HAVE_FASTDDS AND SMCPC_BUILD_BENCHMARKS)
  add_subdirectory(tools/fastdds-pingpong)
endif()

if(SMCPC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
