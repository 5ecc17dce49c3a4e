# ASV Inspect: autonomy stack for aerial service vehicles (Cacace et al.).
# One library target per module (asv_<module>), the `asv` binary in app/.
cmake_minimum_required(VERSION 3.22)
# C is enabled because VTK's CMake export (pulled in by PCL) needs MPI::MPI_C.
project(asv_inspect VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ASV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ASV_BUILD_TESTS "Build the unit and integration tests" ON)
option(ASV_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ASV_USE_CCACHE "Compile through ccache when it is installed" ON)
option(ASV_WERROR "Treat compiler warnings as errors" ON)
# The libFuzzer targets of tests/fuzz (clang only; `make fuzz`, scripts/fuzz.sh):
# everything compiles with -fsanitize=fuzzer-no-link and ASan + UBSan.
option(ASV_FUZZ "Build the libFuzzer targets (tests/fuzz) with clang, ASan and UBSan" OFF)
if(ASV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ASV_FUZZ needs clang (CXX=clang++-14)")
  endif()
  set(ASV_SANITIZE ON CACHE BOOL "" FORCE)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# ccache as the compiler launcher, unless one was given (-DCMAKE_CXX_COMPILER_LAUNCHER=...).
if(ASV_USE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(ASV_CCACHE_PROGRAM ccache)
  if(ASV_CCACHE_PROGRAM)
    set(CMAKE_C_COMPILER_LAUNCHER ${ASV_CCACHE_PROGRAM})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${ASV_CCACHE_PROGRAM})
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AsvDependencies)
include(AsvModule)

if(ASV_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# Modules in dependency order (ARCHITECTURE.md). A module links only to the
# modules to its left, so a wrong include fails to compile.
set(ASV_MODULES core render datasets vision mapping planning sim executive)
foreach(m ${ASV_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
add_subdirectory(scenarios)
add_subdirectory(bench)
add_subdirectory(app)
if(ASV_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
if(ASV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(ASV_BUILD_TESTS)
  # File and function size limits of the module sources (scripts/check-sizes.sh).
  add_test(NAME CheckSizes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check-sizes.sh ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(CheckSizes PROPERTIES LABELS unit TIMEOUT ${ASV_TIMEOUT_UNIT})
endif()
