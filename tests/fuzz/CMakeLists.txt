# libFuzzer targets, clang only (option DARTCATCH_BUILD_FUZZERS). The sources under test are
# compiled into the fuzzer with coverage instrumentation; everything else links normally.
# Their seed corpora (tests/fuzz/corpus/<target>/) also run in CI as ordinary gtests
# (tests/engine/io/natnet_robustness_test.cpp, tests/engine/io/log_corpus_test.cpp).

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

# The throw-log reader over HDF5 file images (docs/log-format.md "Untrusted files"). HDF5 itself
# is linked as shipped (not instrumented).
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
set(_log ${PROJECT_SOURCE_DIR}/engine/io/log)
add_executable(throw_log_reader_fuzz throw_log_reader_fuzz.cpp ${_log}/throw_log_reader.cpp
               ${_log}/hdf5_util.cpp ${_log}/log_schema.cpp)
target_include_directories(throw_log_reader_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/engine)
target_include_directories(throw_log_reader_fuzz SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(throw_log_reader_fuzz PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(throw_log_reader_fuzz PRIVATE dartcatch_model ${HDF5_LIBRARIES})
target_compile_options(throw_log_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=all)
target_link_options(throw_log_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
