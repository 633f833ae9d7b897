# libFuzzer targets, clang only (option DARTCATCH_BUILD_FUZZERS). The sources under test are
# compiled into the fuzzer with coverage instrumentation; everything else links normally.
# Their seed corpora (tests/fuzz/corpus/<target>/) also run in CI as ordinary gtests
# (tests/engine/io/natnet_robustness_test.cpp).

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "DARTCATCH_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++): "
                  "fuzz targets skipped")
  return()
endif()

set(_natnet ${PROJECT_SOURCE_DIR}/engine/io/natnet)
add_executable(natnet_decoder_fuzz natnet_decoder_fuzz.cpp ${_natnet}/codec.cpp
               ${_natnet}/clock.cpp ${_natnet}/client.cpp ${_natnet}/natnet_params.cpp)
target_include_directories(natnet_decoder_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(natnet_decoder_fuzz PRIVATE dartcatch_common)
target_compile_options(natnet_decoder_fuzz PRIVATE -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=all)
target_link_options(natnet_decoder_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
