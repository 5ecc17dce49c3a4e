# Cross-module integration and regression tests: every tests/*_test.cc goes into
# one binary linked with everything (asv_app), registered with ctest (label
# `integration`; the whole missions and long renders also `slow`).
# Golden files live in tests/golden/ (see tests/golden/README.md).
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(_tests)
  add_executable(asv_integration_tests ${_tests})
  target_link_libraries(asv_integration_tests PRIVATE asv_app asv_octomap GTest::gtest GTest::gtest_main)
  target_compile_definitions(asv_integration_tests PRIVATE
    ASV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ASV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    ASV_BINARY="$<TARGET_FILE:asv>")
  add_dependencies(asv_integration_tests asv)
  asv_apply_flags(asv_integration_tests)
  asv_register_gtests(asv_integration_tests LABEL integration
    SLOW "^(BenchPaperCli|ClosedLoopRun|ClosedLoopVision|ClosedLoopGoldenFrames|Policy/ClosedLoopPopup|ReplayRendered|MappingTruth|VisionVoEuroc|LowlevelWallPi)\\.")

  # ReplayRendered's tests share one rendered sequence: a ctest fixture renders
  # it once (the tests render it themselves when run outside ctest).
  set(_seq ${CMAKE_CURRENT_BINARY_DIR}/replay_rendered)
  add_test(NAME ReplayRendered.RenderSequence
    COMMAND sh -c "rm -rf '${_seq}' && mkdir -p '${_seq}' && LP_NUM_THREADS=1 '$<TARGET_FILE:asv>' render indoor-test1 --out '${_seq}/seq' --duration 6 > '${_seq}/render.log' 2>&1")
  add_test(NAME ReplayRendered.RemoveSequence COMMAND ${CMAKE_COMMAND} -E rm -rf ${_seq})
  set_tests_properties(ReplayRendered.RenderSequence PROPERTIES
    FIXTURES_SETUP replay_rendered LABELS "integration;slow" TIMEOUT ${ASV_TIMEOUT_SLOW})
  set_tests_properties(ReplayRendered.RemoveSequence PROPERTIES
    FIXTURES_CLEANUP replay_rendered LABELS "integration;slow" TIMEOUT ${ASV_TIMEOUT_INTEGRATION})
  set(_inc ${CMAKE_CURRENT_BINARY_DIR}/replay_rendered_fixture.cmake)
  file(WRITE ${_inc}
"foreach(_t IN LISTS asv_integration_tests_TESTS)
  if(_t MATCHES [==[^ReplayRendered\\.]==])
    set_tests_properties(\${_t} PROPERTIES FIXTURES_REQUIRED replay_rendered
      ENVIRONMENT \"LP_NUM_THREADS=1;ASV_REPLAY_RENDERED_DIR=${_seq}\")
  endif()
endforeach()
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_inc})
endif()

# The campaign incident report (scripts/campaign-incidents.py) on a campaign
# folder the test writes: one incident per object, with the let-go before it.
add_test(NAME CampaignIncidents
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test-campaign-incidents.sh)
set_tests_properties(CampaignIncidents PROPERTIES LABELS "unit" TIMEOUT ${ASV_TIMEOUT_UNIT})

# GNU parallel as a campaign's engine (scripts/sweep/test-parallel.sh): 3 shards
# merged equal the unsharded sweep; a killed shard's rerun redoes only its
# unfinished runs. Skipped (77) where GNU parallel is not installed.
add_test(NAME SweepParallel
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/sweep/test-parallel.sh ${PROJECT_BINARY_DIR})
set_tests_properties(SweepParallel PROPERTIES SKIP_RETURN_CODE 77 LABELS "integration;slow"
  TIMEOUT ${ASV_TIMEOUT_SLOW} ENVIRONMENT "LP_NUM_THREADS=1")

# A run's report.html and summary.html in headless Chromium
# (scripts/sweep/test-browser.sh): screenshots not blank, no console error,
# every plot element with a rendered size. The screenshots stay in
# BUILD/browser-check/ (report.png, summary.png). Skipped (77) where chromium
# is not installed.
add_test(NAME SweepBrowser
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/sweep/test-browser.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_BINARY_DIR}/browser-check)
set_tests_properties(SweepBrowser PROPERTIES SKIP_RETURN_CODE 77 LABELS "integration;slow"
  TIMEOUT ${ASV_TIMEOUT_INTEGRATION})
