# The engine: C++20 + Eigen, no Qt. One static library per layer (docs/architecture.md) so that a
# test or a tool links only what it needs. Sources are picked up per folder.

function(dartcatch_engine_library name folder)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(_src)
    add_library(${name} STATIC ${_src})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARGN} PRIVATE dartcatch_warnings)
    target_compile_features(${name} PUBLIC cxx_std_20)
  else()  # a layer that has headers only (so far)
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
  add_library(dartcatch::${folder} ALIAS ${name})
endfunction()

dartcatch_engine_library(dartcatch_common common Eigen3::Eigen yaml-cpp)
dartcatch_engine_library(dartcatch_model model dartcatch_common)
dartcatch_engine_library(dartcatch_control control dartcatch_model)
dartcatch_engine_library(dartcatch_motion motion dartcatch_common)
dartcatch_engine_library(dartcatch_tracking tracking dartcatch_model)
dartcatch_engine_library(dartcatch_sim sim dartcatch_tracking)
# Real-time primitives (engine/runtime/rt/, docs/runtime.md): bootstrap, periodic clock,
# histograms, mailbox, ring, threads. Own library below io so that io::Config can hold their
# parameters; part of the runtime layer (namespace dartcatch::runtime).
file(GLOB _rt_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/rt/*.cpp)
add_library(dartcatch_rt STATIC ${_rt_src})
target_include_directories(dartcatch_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dartcatch_rt PUBLIC dartcatch_common Threads::Threads
                      PRIVATE dartcatch_warnings)
target_compile_features(dartcatch_rt PUBLIC cxx_std_20)
add_library(dartcatch::rt ALIAS dartcatch_rt)
dartcatch_engine_library(dartcatch_io io dartcatch_model dartcatch_control dartcatch_motion
                         dartcatch_tracking dartcatch_sim dartcatch_rt)
# The NatNet client and codec (engine/io/natnet/, docs/natnet.md) are part of dartcatch_io.
file(GLOB _natnet_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/natnet/*.cpp)
target_sources(dartcatch_io PRIVATE ${_natnet_src})
# The drive bus (engine/io/drive_bus/, docs/drive-bus.md) too.
file(GLOB _drive_bus_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/drive_bus/*.cpp)
target_sources(dartcatch_io PRIVATE ${_drive_bus_src})
# The flight recorder (engine/io/log/, docs/log-format.md): HDF5 through its C API.
enable_language(C)  # FindHDF5 try-compiles a C file
find_package(HDF5 REQUIRED COMPONENTS C)
file(GLOB _log_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/log/*.cpp)
target_sources(dartcatch_io PRIVATE ${_log_src})
target_include_directories(dartcatch_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})  # tests tamper
target_compile_definitions(dartcatch_io PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(dartcatch_io PUBLIC ${HDF5_LIBRARIES} Threads::Threads)
# Software version in every throw log: the project version and `git describe` at configure time.
find_package(Git QUIET)
set(DARTCATCH_GIT_DESCRIBE "")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE DARTCATCH_GIT_DESCRIBE
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
target_compile_definitions(dartcatch_io PRIVATE
  DARTCATCH_CONFIG_DIR="${PROJECT_SOURCE_DIR}/resources/config"
  DARTCATCH_VERSION="${PROJECT_VERSION}"
  DARTCATCH_GIT_DESCRIBE="${DARTCATCH_GIT_DESCRIBE}")

add_library(dartcatch_engine INTERFACE)
add_library(dartcatch::engine ALIAS dartcatch_engine)
dartcatch_engine_library(dartcatch_runtime runtime dartcatch_io)
target_link_libraries(dartcatch_engine INTERFACE dartcatch_runtime)

# Offline reference solutions (IPOPT, Debian's coinor-libipopt-dev): never linked into the
# real-time engine, used by tests and report commands to check the real-time algorithms.
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
endif()
file(GLOB _reference_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
if(IPOPT_FOUND AND _reference_src)
  add_library(dartcatch_reference STATIC ${_reference_src})
  target_include_directories(dartcatch_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dartcatch_reference PUBLIC dartcatch_engine PkgConfig::IPOPT
                        PRIVATE dartcatch_warnings)
endif()
