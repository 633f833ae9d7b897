# Unit, property and closed-loop tests (GoogleTest + rapidcheck) and the benchmark executable.

if(DARTCATCH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(rapidcheck REQUIRED)
  include(GoogleTest)

  # Helpers shared by tests: allocation counter, reference data paths.
  add_library(dartcatch_test_support STATIC support/alloc_counter.cpp)
  target_include_directories(dartcatch_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dartcatch_test_support PUBLIC dartcatch::engine GTest::gtest)

  # One test executable per engine layer: tests/engine/<layer>/*.cpp -> test_<layer>.
  function(dartcatch_layer_test layer)
    file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/${layer}/*.cpp)
    if(NOT _src)
      return()
    endif()
    add_executable(test_${layer} ${_src})
    target_link_libraries(test_${layer} PRIVATE dartcatch_test_support dartcatch::engine
                          rapidcheck rapidcheck_gtest GTest::gtest_main ${ARGN})
    target_compile_definitions(test_${layer} PRIVATE
                               DARTCATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # Under ThreadSanitizer only the tests that run threads are discovered (and so run):
    # DARTCATCH_TSAN_FILTER_<layer> (a --gtest_filter), all of a layer without one.
    set(_filter)
    if(DARTCATCH_SANITIZE MATCHES "thread" AND DEFINED DARTCATCH_TSAN_FILTER_${layer})
      set(_filter TEST_FILTER "${DARTCATCH_TSAN_FILTER_${layer}}")
    endif()
    gtest_discover_tests(test_${layer} DISCOVERY_MODE PRE_TEST ${_filter}
                         PROPERTIES LABELS "engine;${layer}" DISCOVERY_TIMEOUT 60)
  endfunction()

  # The threaded tests of test_io: the recorder's logger thread, the UDP drive bus against a
  # peer thread, the NatNet client against a server thread and the server's handshake thread.
  # (test_runtime and test_process are threaded throughout.)
  set(DARTCATCH_TSAN_FILTER_io "FlightRecorder.*:UdpDriveBus.*:NatNetClient.*:NatNetServer.*")

  # Note: gtest_discover_tests' LABELS "engine;${layer}" arrives as the single label engine
  # (set_tests_properties takes the second word for a property name). The tsan preset builds
  # test_runtime, test_io and test_process only and selects labels engine and app (the label of
  # test_process), which leaves out the NOT_BUILT placeholders of the executables it skips.
  foreach(layer common model control motion tracking sim io runtime calibration)
    dartcatch_layer_test(${layer})
  endforeach()

  # Tests of the application layer (report figures; the GUI tests join them later).
  if(DARTCATCH_BUILD_APPS)
    file(GLOB _app_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
    add_executable(test_app ${_app_src})
    target_link_libraries(test_app PRIVATE dartcatch_report GTest::gtest_main)
    # The CLI tests that start an engine in real time with the shipped realtime.yaml (SCHED_FIFO
    # 80, pinned to CPU 1: console, realtime, rt latency) are real-time peers of the process
    # tests: side by side on a 2-core machine they starved each other (a fresh clone's
    # CliCalibrateRobot steps stalled 100 ms and stopped on "no feasible cable force
    # distribution" while CliLog.RealtimeWritesItsSessionLogBesideTheThrowLogs ran).
    set(_realtime_app_tests "CliConsole.*:CliLog.Realtime*:CliJson.Realtime*:CliJson.RtLatency*")
    gtest_discover_tests(test_app DISCOVERY_MODE PRE_TEST TEST_FILTER "-${_realtime_app_tests}"
                         PROPERTIES LABELS "app" ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
    gtest_discover_tests(test_app DISCOVERY_MODE PRE_TEST TEST_FILTER "${_realtime_app_tests}"
                         PROPERTIES LABELS "app" ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                         RESOURCE_LOCK realtime_peers)
    # CLI tests run dartcatch-cli as a child process (tests/app/cli_*_test.cpp) and parse its
    # JSON with nlohmann/json.
    find_package(nlohmann_json 3.2 REQUIRED)
    target_link_libraries(test_app PRIVATE dartcatch_test_support dartcatch::engine
                          nlohmann_json::nlohmann_json)
    target_include_directories(test_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(test_app PRIVATE DARTCATCH_CLI_EXE="$<TARGET_FILE:dartcatch-cli>"
                               DARTCATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(test_app dartcatch-cli)
  endif()

  # dartcatch-sim without the other applications (engine and CLI11, no Qt), for the process
  # tests in a build with DARTCATCH_BUILD_APPS OFF (the tsan preset). The same two lines as in
  # app/CMakeLists.txt.
  option(DARTCATCH_BUILD_SIM "Build dartcatch-sim and test_process without the other apps" OFF)
  if(DARTCATCH_BUILD_SIM AND NOT TARGET dartcatch-sim)
    find_package(CLI11 REQUIRED)
    add_executable(dartcatch-sim ${PROJECT_SOURCE_DIR}/app/sim/main.cpp)
    target_link_libraries(dartcatch-sim PRIVATE dartcatch::engine CLI11::CLI11 dartcatch_warnings)
  endif()

  # The simulator as a separate process (tests/process/*.cpp): starts dartcatch-sim as a child
  # and talks to it over loopback sockets, as the engine would.
  if(TARGET dartcatch-sim)
    file(GLOB _process_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/process/*.cpp)
    if(_process_src)
      add_executable(test_process ${_process_src})
      target_link_libraries(test_process PRIVATE dartcatch_test_support dartcatch::engine
                            GTest::gtest_main)
      target_compile_definitions(test_process PRIVATE
                                 DARTCATCH_SIM_EXE="$<TARGET_FILE:dartcatch-sim>")
      target_include_directories(test_process PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      add_dependencies(test_process dartcatch-sim)
      # The commissioning steps of dartcatch-cli against dartcatch-sim (calibrate_robot_*): only
      # where the CLI is built (not in the tsan preset's engine-only build).
      if(TARGET dartcatch-cli)
        find_package(nlohmann_json 3.2 REQUIRED)
        target_link_libraries(test_process PRIVATE nlohmann_json::nlohmann_json)
        target_compile_definitions(test_process PRIVATE
                                   DARTCATCH_CLI_EXE="$<TARGET_FILE:dartcatch-cli>")
        add_dependencies(test_process dartcatch-cli)
      endif()
      # Two processes exchanging data every 125 µs in real time: one such test at a time (with
      # the GUI tests' own run against dartcatch-sim), or on a 2-core machine they starve each
      # other — a simulator that falls behind real time slips its camera clock.
      # One label only: gtest_discover_tests flattens a list, and "app;process" had turned
      # RESOURCE_LOCK into the value of a property named "process" — no lock at all (the GUI
      # tests' wizard and CliCalibrateRobot ran side by side in a fresh clone and starved each
      # other: "no feasible cable force distribution" after 150 ms stalls).
      gtest_discover_tests(test_process DISCOVERY_MODE PRE_TEST PROPERTIES LABELS app
                           RESOURCE_LOCK realtime_peers)
    endif()
  endif()

  # GUI tests (Qt Test, tests/ui/*.cpp, one executable with its own main). QOpenGLWidget needs a
  # real X server: under xvfb-run when it exists, else the offscreen platform (the views then
  # take the 2D fallback). Screenshots go to ${CMAKE_BINARY_DIR}/artifacts.
  if(DARTCATCH_BUILD_APPS AND TARGET dartcatch_ui)
    find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
    file(GLOB _ui_test_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ui/*.cpp
         ${CMAKE_CURRENT_SOURCE_DIR}/ui/*.hpp)
    add_executable(test_ui ${_ui_test_src})
    set_target_properties(test_ui PROPERTIES AUTOMOC ON)
    target_link_libraries(test_ui PRIVATE dartcatch_ui Qt6::Test)
    target_include_directories(test_ui PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/*.hpp
    target_compile_definitions(test_ui PRIVATE DARTCATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               DARTCATCH_ARTIFACT_DIR="${CMAKE_BINARY_DIR}/artifacts"
                               DARTCATCH_CLI_EXE="$<TARGET_FILE:dartcatch-cli>"
                               DARTCATCH_SIM_EXE="$<TARGET_FILE:dartcatch-sim>")
    # the calibration wizard's steps, on the simulation and on dartcatch-sim over its sockets
    add_dependencies(test_ui dartcatch-cli dartcatch-sim)
    find_program(DARTCATCH_XVFB_RUN xvfb-run)
    if(DARTCATCH_XVFB_RUN)
      add_test(NAME test_ui COMMAND ${DARTCATCH_XVFB_RUN} -a -s "-screen 0 1920x1200x24"
               $<TARGET_FILE:test_ui>)
    else()
      add_test(NAME test_ui COMMAND test_ui)
      set_tests_properties(test_ui PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen;DARTCATCH_NO_GL=1")
    endif()
    set_tests_properties(test_ui PROPERTIES LABELS "ui" TIMEOUT 300)  # 30–60 s here; CI may be slower
    # Its calibration wizard moves dartcatch-sim in real time: not beside test_process's peers.
    set_tests_properties(test_ui PROPERTIES RESOURCE_LOCK realtime_peers)
  endif()

  # Tests against the offline IPOPT reference solutions (engine/reference/).
  if(TARGET dartcatch_reference)
    file(GLOB _ref_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp)
    if(_ref_src)
      add_executable(test_reference ${_ref_src})
      target_link_libraries(test_reference PRIVATE dartcatch_test_support dartcatch::engine
                            dartcatch_reference rapidcheck rapidcheck_gtest GTest::gtest_main)
      target_compile_definitions(test_reference PRIVATE
                                 DARTCATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      gtest_discover_tests(test_reference DISCOVERY_MODE PRE_TEST
                           PROPERTIES LABELS "engine;reference" DISCOVERY_TIMEOUT 60)
    endif()
  endif()
endif()

if(DARTCATCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB _bench_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(dartcatch-bench ${_bench_src})
  target_include_directories(dartcatch-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dartcatch-bench PRIVATE dartcatch::engine benchmark::benchmark
                        benchmark::benchmark_main)
  target_compile_definitions(dartcatch-bench PRIVATE DARTCATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
