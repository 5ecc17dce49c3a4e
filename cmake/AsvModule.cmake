# asv_module(NAME [DEPS target...]): the library asv_NAME from NAME/src/*.cc
# (excluding *_test.cc), public headers in NAME/include/asv/NAME/, and one test
# binary asv_NAME_tests from NAME/src/*_test.cc registered with ctest.
# Project code builds with warnings as errors.

# -Wno-restrict: GCC 12 false positives in std::string (GCC bug 105651).
set(ASV_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wno-error=deprecated-declarations -Wno-restrict)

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
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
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
    gtest_discover_tests(asv_${name}_tests DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "LP_NUM_THREADS=1")
  endif()
endfunction()
