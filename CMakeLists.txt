cmake_minimum_required(VERSION 3.25)
project(NomoFC VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(NOMO_WERROR "Treat warnings as errors on project code" ON)
option(NOMO_BUILD_TESTS "Build the GoogleTest suites" ON)
option(NOMO_BUILD_BENCHMARKS "Build the nomo-bench-* benchmarks" ON)
option(NOMO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NOMO_FUZZ "Build the libFuzzer targets (clang only)" OFF)

find_program(NOMO_CCACHE ccache)
if(NOMO_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${NOMO_CCACHE}")
endif()

# The project root's sibling holds the shared reference and traces; tests read them from here.
set(NOMO_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Path to the shared/ folder (reference, traces)")
set(NOMO_CONFIG_DIR "${CMAKE_SOURCE_DIR}/config")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(NomoTargets)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)

if(NOMO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(NOMO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Layers, bottom up (../shared/docs/architecture.md). A folder joins when its first code arrives.
add_subdirectory(core)
add_subdirectory(optim)
add_subdirectory(simserver_client)
add_subdirectory(simserver)
add_subdirectory(locomotion)
add_subdirectory(field2d)
add_subdirectory(bus)
add_subdirectory(strategy)
add_subdirectory(agent)
add_subdirectory(coach)
if(NOT NOMO_FUZZ)
  add_subdirectory(viewer)
  add_subdirectory(tools)
endif()

if(NOMO_BUILD_TESTS OR NOMO_BUILD_BENCHMARKS)
  add_subdirectory(tests)
endif()
if(NOMO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
