find_package(CLI11 REQUIRED)
add_executable(dartcatch-cli cli/main.cpp)
target_link_libraries(dartcatch-cli PRIVATE dartcatch::engine CLI11::CLI11 dartcatch_warnings)
