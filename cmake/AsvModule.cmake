# asv_module(NAME [DEPS target...] [PRIVATE_DEPS target...] [SLOW_TESTS regex]):
# the library asv_NAME from NAME/src/*.cc (excluding *_test.cc), public headers
# in NAME/include/asv/NAME/, and one test binary asv_NAME_tests from
# NAME/src/*_test.cc registered with ctest (see asv_register_gtests).
# Project code builds with warnings as errors.

# -Wno-restrict: GCC 12 false positives in std::string (GCC bug 105651).
# ASV_WERROR=OFF (the fuzz build with clang, whose warnings differ) keeps them warnings.
set(ASV_WARNINGS -Wall -Wextra -Wpedantic)
if(ASV_WERROR)
  list(APPEND ASV_WARNINGS -Werror)
endif()
list(APPEND ASV_WARNINGS -Wno-error=deprecated-declarations)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND ASV_WARNINGS -Wno-restrict)
endif()

function(asv_apply_flags target)
  target_compile_options(${target} PRIVATE ${ASV_WARNINGS})
  if(ASV_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    # Eigen turns its glibc-malloc shortcut off under ASan and then frees with
    # handmade_aligned_free, but Debian's PCL/Ceres allocate Eigen-aligned
    # buffers with plain malloc (16-byte aligned on x86_64 glibc). Keep the
    # project on the same allocator as the prebuilt libraries it shares them with.
    target_compile_definitions(${target} PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

function(asv_module name)
  cmake_parse_arguments(ARG "" "SLOW_TESTS" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB _all CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
  set(_srcs)
  set(_tests)
  foreach(f ${_all})
    if(f MATCHES "_test\\.cc$")
      list(APPEND _tests ${f})
    else()
      list(APPEND _srcs ${f})
    endif()
  endforeach()
  if(NOT _srcs)
    # A module whose sources have not landed yet: headers and dependencies only.
    add_library(asv_${name} INTERFACE)
    target_include_directories(asv_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(asv_${name} INTERFACE ${ARG_DEPS} ${ARG_PRIVATE_DEPS})
  else()
    add_library(asv_${name} ${_srcs})
    target_include_directories(asv_${name}
      PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(asv_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    asv_apply_flags(asv_${name})
  endif()
  if(ASV_BUILD_TESTS AND _tests)
    add_executable(asv_${name}_tests ${_tests})
    target_include_directories(asv_${name}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(asv_${name}_tests PRIVATE asv_${name} ${ARG_PRIVATE_DEPS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(asv_${name}_tests PRIVATE
      ASV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ASV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
    asv_apply_flags(asv_${name}_tests)
    asv_register_gtests(asv_${name}_tests LABEL unit SLOW "${ARG_SLOW_TESTS}")
  endif()
endfunction()

# Per-test timeouts (seconds) by label.
set(ASV_TIMEOUT_UNIT 120)
set(ASV_TIMEOUT_INTEGRATION 600)
set(ASV_TIMEOUT_SLOW 1500)

# asv_register_gtests(TARGET LABEL unit|integration [SLOW regex] [PROPERTIES ...]):
# registers every gtest of TARGET with ctest (discovered after the build), with
# LP_NUM_THREADS=1, the label LABEL and its timeout. Tests whose full name
# (Suite.Test, Prefix/Suite.Test/Param) matches the regex SLOW are labelled
# `slow` instead of `unit` (or `integration;slow`) and get the slow timeout, so
# that `ctest -L unit` is the fast subset. PROPERTIES: more test properties for
# every test of TARGET.
function(asv_register_gtests target)
  cmake_parse_arguments(ARG "" "LABEL;SLOW" "PROPERTIES" ${ARGN})
  string(TOUPPER ${ARG_LABEL} _l)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_LIST ${target}_TESTS
    PROPERTIES ENVIRONMENT "LP_NUM_THREADS=1" LABELS ${ARG_LABEL} TIMEOUT ${ASV_TIMEOUT_${_l}} ${ARG_PROPERTIES})
  if(ARG_SLOW)
    if(ARG_LABEL STREQUAL "unit")
      set(_labels "slow")
    else()
      set(_labels "${ARG_LABEL};slow")
    endif()
    # Runs in ctest after the discovered tests' include file (same directory, added later).
    set(_inc ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
    file(WRITE ${_inc}
"foreach(_t IN LISTS ${target}_TESTS)
  if(_t MATCHES [==[${ARG_SLOW}]==])
    set_tests_properties(\${_t} PROPERTIES LABELS \"${_labels}\" TIMEOUT ${ASV_TIMEOUT_SLOW})
  endif()
endforeach()
")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_inc})
  endif()
endfunction()
