cmake_minimum_required(VERSION 3.25)
project(dartcatch VERSION 0.1.0 LANGUAGES CXX)

# ---- options ----------------------------------------------------------------
option(DARTCATCH_BUILD_APPS "Build the executables in app/ (needs Qt 6 for reports)" ON)
option(DARTCATCH_BUILD_TESTS "Build the tests in tests/" ON)
option(DARTCATCH_BUILD_BENCHMARKS "Build dartcatch-bench (Google Benchmark)" ON)
option(DARTCATCH_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
set(DARTCATCH_SANITIZE "" CACHE STRING "Sanitizers for every target: '', 'address,undefined' or 'thread'")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/DartcatchToolchain.cmake)

# ---- dependencies (all from Debian 12 packages, see scripts/setup.sh) ------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(engine)
if(DARTCATCH_BUILD_APPS)
  add_subdirectory(ui)
  add_subdirectory(app)
endif()
if(DARTCATCH_BUILD_TESTS OR DARTCATCH_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DARTCATCH_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
