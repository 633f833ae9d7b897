# Compiler settings shared by every target: warnings, sanitizers, ccache.

# ccache with paths relative to the source tree, so that a fresh clone in another folder (CI)
# reuses the objects of earlier builds.
find_program(DARTCATCH_CCACHE ccache)
if(DARTCATCH_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
                                  CCACHE_NOHASHDIR=1 ${DARTCATCH_CCACHE})
endif()

add_library(dartcatch_warnings INTERFACE)
target_compile_options(dartcatch_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference
                       -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)

if(DARTCATCH_SANITIZE)
  message(STATUS "dartcatch: sanitizers ${DARTCATCH_SANITIZE}")
  add_compile_options(-fsanitize=${DARTCATCH_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${DARTCATCH_SANITIZE})
endif()
