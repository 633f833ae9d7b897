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

# spdlog (Debian libspdlog-dev): the session log of the non-real-time threads
# (common/session_log.hpp).
find_package(spdlog REQUIRED)
dartcatch_engine_library(dartcatch_common common Eigen3::Eigen yaml-cpp spdlog::spdlog)
dartcatch_engine_library(dartcatch_model model dartcatch_common)
dartcatch_engine_library(dartcatch_control control dartcatch_model)
dartcatch_engine_library(dartcatch_motion motion dartcatch_common)
dartcatch_engine_library(dartcatch_tracking tracking dartcatch_model)
# Transport and file formats (engine/io/): IPv4 endpoints (io/endpoint.hpp), the NatNet client and codec (io/natnet/,
# docs/natnet.md), the drive bus (io/drive_bus/, docs/drive-bus.md), the flight recorder and throw
# logs (io/log/, docs/log-format.md; HDF5 through its C API). Includes nothing above common/ and
# model/ (docs/architecture.md).
file(GLOB _io_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/natnet/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/io/drive_bus/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/log/*.cpp)
add_library(dartcatch_io STATIC ${_io_src})
target_include_directories(dartcatch_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dartcatch_io PUBLIC dartcatch_model PRIVATE dartcatch_warnings)
target_compile_features(dartcatch_io PUBLIC cxx_std_20)
add_library(dartcatch::io ALIAS dartcatch_io)
# The simulated world (engine/sim/): plant, drives, cameras, thrower. Shares no code with
# tracking/ (the estimator is judged on it); uses io's transports (the in-process drive bus sits
# beside the UDP one, the simulator's NatNet server).
dartcatch_engine_library(dartcatch_sim sim dartcatch_model dartcatch_io)
# The shipped simulated worlds (sim/world.hpp, docs/simulator.md "Worlds").
target_compile_definitions(dartcatch_sim PRIVATE
  DARTCATCH_WORLDS_DIR="${PROJECT_SOURCE_DIR}/resources/worlds")
# Real-time primitives (engine/runtime/rt/, docs/runtime.md): bootstrap, periodic clock,
# histograms, mailbox, ring, threads; and the runtime layer's parameters (runtime.yaml,
# realtime.yaml). Below config/ so that config::Config can hold their parameters; part of the
# runtime layer (namespace dartcatch::runtime).
file(GLOB _rt_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/rt/*.cpp)
add_library(dartcatch_rt STATIC ${_rt_src} ${CMAKE_CURRENT_SOURCE_DIR}/runtime/runtime_params.cpp)
target_include_directories(dartcatch_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dartcatch_rt PUBLIC dartcatch_common Threads::Threads
                      PRIVATE dartcatch_warnings)
target_compile_features(dartcatch_rt PUBLIC cxx_std_20)
add_library(dartcatch::rt ALIAS dartcatch_rt)
enable_language(C)  # FindHDF5 try-compiles a C file
find_package(HDF5 REQUIRED COMPONENTS C)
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
  DARTCATCH_VERSION="${PROJECT_VERSION}"
  DARTCATCH_GIT_DESCRIBE="${DARTCATCH_GIT_DESCRIBE}")

# The composition of the configuration (engine/config/): every layer parses its own parameters;
# config::Config gathers them from the YAML folder.
dartcatch_engine_library(dartcatch_config config dartcatch_control dartcatch_motion
                         dartcatch_tracking dartcatch_sim dartcatch_io dartcatch_rt)
target_compile_definitions(dartcatch_config PRIVATE
  DARTCATCH_CONFIG_DIR="${PROJECT_SOURCE_DIR}/resources/config")

add_library(dartcatch_engine INTERFACE)
add_library(dartcatch::engine ALIAS dartcatch_engine)
dartcatch_engine_library(dartcatch_runtime runtime dartcatch_config dartcatch_rt)
# runtime_params.cpp is compiled into dartcatch_rt (below config/).
get_target_property(_runtime_src dartcatch_runtime SOURCES)
list(FILTER _runtime_src EXCLUDE REGEX "runtime_params\\.cpp$")
set_target_properties(dartcatch_runtime PROPERTIES SOURCES "${_runtime_src}")
# Replay of throw logs (engine/runtime/replay/): the tracking replay and the motion re-run.
file(GLOB _replay_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/replay/*.cpp)
add_library(dartcatch_replay STATIC ${_replay_src})
target_link_libraries(dartcatch_replay PUBLIC dartcatch_runtime PRIVATE dartcatch_warnings)
add_library(dartcatch::replay ALIAS dartcatch_replay)
# Commissioning (engine/calibration/, docs/commissioning.md): the fits that identify what the
# configuration lacks (dart constants, frame mode) from camera data; offline, never in the
# real-time path.
dartcatch_engine_library(dartcatch_calibration calibration dartcatch_runtime)
target_link_libraries(dartcatch_engine INTERFACE dartcatch_runtime dartcatch_replay
                      dartcatch_calibration)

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
