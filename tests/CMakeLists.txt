# Cross-module integration and regression tests: every tests/*_test.cc goes into
# one binary linked with everything (asv_app), registered with ctest.
# Golden files live in tests/golden/ (see tests/golden/README.md).
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(_tests)
  add_executable(asv_integration_tests ${_tests})
  target_link_libraries(asv_integration_tests PRIVATE asv_app GTest::gtest GTest::gtest_main)
  target_compile_definitions(asv_integration_tests PRIVATE
    ASV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ASV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    ASV_BINARY="$<TARGET_FILE:asv>")
  add_dependencies(asv_integration_tests asv)
  asv_apply_flags(asv_integration_tests)
  gtest_discover_tests(asv_integration_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "LP_NUM_THREADS=1")
endif()
