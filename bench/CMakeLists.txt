# Benchmarks. bench/src/*.cc: measuring code shared by the Google Benchmark
# programs and by `asv bench ...` (library asv_benchlib, linked into the app;
# it measures with its own timers, so the shipped `asv` does not need Google
# Benchmark). bench/*_bench.cc: one Google Benchmark program each
# (asv_bench_<name>), built only with ASV_BUILD_BENCH=ON; scripts/bench.sh runs them.
# Results are recorded in bench/RESULTS.md with date and machine.
file(GLOB _lib CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
set(_mods asv_scenarios)
foreach(m ${ASV_MODULES})
  if(TARGET asv_${m})
    list(APPEND _mods asv_${m})
  endif()
endforeach()
if(_lib)
  add_library(asv_benchlib ${_lib})
  target_include_directories(asv_benchlib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(asv_benchlib PUBLIC ${_mods})
  asv_apply_flags(asv_benchlib)
endif()
if(ASV_BUILD_BENCH)
  file(GLOB _progs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
  foreach(f ${_progs})
    get_filename_component(_n ${f} NAME_WE)
    string(REGEX REPLACE "_bench$" "" _n ${_n})
    add_executable(asv_bench_${_n} ${f})
    target_link_libraries(asv_bench_${_n} PRIVATE ${_mods} benchmark::benchmark benchmark::benchmark_main)
    if(TARGET asv_benchlib)
      target_link_libraries(asv_bench_${_n} PRIVATE asv_benchlib)
    endif()
    # Where the real data sets are (../shared/data beside the repository), as the tests have it.
    target_compile_definitions(asv_bench_${_n} PRIVATE ASV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
    asv_apply_flags(asv_bench_${_n})
  endforeach()
endif()
