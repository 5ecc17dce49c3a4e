# libFuzzer targets, one per parser: tests/fuzz/fuzz_<name>.cc -> fuzz_<name>,
# seed corpus in tests/fuzz/corpus/fuzz_<name>/. Built only with -DASV_FUZZ=ON
# (clang; scripts/fuzz.sh configures build-fuzz/). `asv_fuzz` builds them all.
# The command-script and Moving AI parsers are compiled from their own module
# sources into a small library (they need core only), so the fuzz build does
# not compile the planner and executive under the sanitizers.
add_library(asv_fuzz_parsers STATIC
  ${PROJECT_SOURCE_DIR}/executive/src/command_script.cc
  ${PROJECT_SOURCE_DIR}/planning/src/supercover.cc)
target_include_directories(asv_fuzz_parsers PUBLIC
  ${PROJECT_SOURCE_DIR}/executive/include ${PROJECT_SOURCE_DIR}/planning/include ${PROJECT_SOURCE_DIR}/mapping/include)
target_link_libraries(asv_fuzz_parsers PUBLIC asv_core)
asv_apply_flags(asv_fuzz_parsers)

add_custom_target(asv_fuzz)
file(GLOB _fuzz CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cc)
foreach(f ${_fuzz})
  get_filename_component(_n ${f} NAME_WE)
  add_executable(${_n} ${f})
  target_link_libraries(${_n} PRIVATE asv_fuzz_parsers asv_datasets asv_mapping)
  asv_apply_flags(${_n})
  target_link_options(${_n} PRIVATE -fsanitize=fuzzer)
  add_dependencies(asv_fuzz ${_n})
endforeach()
