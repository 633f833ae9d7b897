find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)  # every JSON the CLI prints (Debian nlohmann-json3-dev)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui)

# PNG figures for the report commands (QPainter on QImage, no display needed).
add_library(dartcatch_report STATIC report/plot.cpp)
target_include_directories(dartcatch_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dartcatch_report PUBLIC Qt6::Gui PRIVATE dartcatch_warnings)

# dartcatch-cli: one file per command group, app/cli/cmd_*.cpp, registered in main.cpp.
file(GLOB _cli_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(dartcatch-cli ${_cli_src})
target_link_libraries(dartcatch-cli PRIVATE dartcatch::engine dartcatch_report CLI11::CLI11
                      nlohmann_json::nlohmann_json dartcatch_warnings)
if(TARGET dartcatch_reference)
  target_link_libraries(dartcatch-cli PRIVATE dartcatch_reference)
  target_compile_definitions(dartcatch-cli PRIVATE DARTCATCH_HAVE_REFERENCE=1)
endif()

# dartcatch-sim: the simulator as a separate process (README, docs/drive-bus.md). Engine only.
add_executable(dartcatch-sim sim/main.cpp)
target_link_libraries(dartcatch-sim PRIVATE dartcatch::engine CLI11::CLI11 dartcatch_warnings)

# dartcatch: the operator GUI (ui/, docs/operator-app.md) on the embedded simulator. Built once
# the runtime provides make_simulated_engine.
file(GLOB _runtime_src ${PROJECT_SOURCE_DIR}/engine/runtime/*.cpp)
set(_have_sim_engine OFF)
foreach(_f ${_runtime_src})
  file(STRINGS ${_f} _hit REGEX "make_simulated_engine\\(")
  if(_hit)
    set(_have_sim_engine ON)
  endif()
endforeach()
if(TARGET dartcatch_ui AND _have_sim_engine)
  add_executable(dartcatch gui/main.cpp)
  target_link_libraries(dartcatch PRIVATE dartcatch_ui dartcatch_warnings)
else()
  message(STATUS "dartcatch GUI: not built (runtime::make_simulated_engine not implemented yet)")
endif()
