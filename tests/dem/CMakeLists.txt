add_executable(dem_tests
  contact_law_test.cpp
  contact_batch_test.cpp
  collision_test.cpp
  engine_test.cpp
  scenario_test.cpp
  column_test.cpp
  restart_test.cpp
  measure_test.cpp
  thread_balance_test.cpp
  import_test.cpp
  validation_test.cpp
  fuzz_regression_test.cpp
  column_analysis_test.cpp
  elastic_energy_test.cpp
  bead_stack_test.cpp
  run_file_layout_test.cpp)
target_link_libraries(dem_tests PRIVATE Siloscope::dem GSL::gsl GTest::gtest_main)
target_include_directories(dem_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(dem_tests PRIVATE SILOSCOPE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                           SILOSCOPE_FUZZ_REGRESSIONS="${PROJECT_SOURCE_DIR}/tests/fuzz/regressions")
gtest_discover_tests(dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The dem binary itself: exit codes, one-line errors, output files (dem_cli_test.sh).
foreach(case FullDiskWriteExitsOneAndKeepsTheEarlierFile ResumeOfACorruptOrNonHdf5FileIsAnError
             OutputPathIsCheckedBeforeTheRun OptionErrorsAreOneLineAndExitOne
             BadScenarioValuesFailBeforeTheRun)
  add_test(NAME DemCli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dem_cli_test.sh $<TARGET_FILE:dem> ${case})
  set_tests_properties(DemCli.${case} PROPERTIES TIMEOUT 120 ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()

# ParaView (pvpython) opening a run's XDMF sidecar: only where ParaView is installed (it is too
# big for CI's machine), so the test is registered only if pvpython is found.
find_program(SILOSCOPE_PVPYTHON pvpython)
if(SILOSCOPE_PVPYTHON)
  add_test(NAME DemParaView.XdmfPointsPerFrameAreThePouredBeads
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview_xdmf_test.sh $<TARGET_FILE:dem>
                   ${SILOSCOPE_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/paraview_xdmf_check.py)
  set_tests_properties(DemParaView.XdmfPointsPerFrameAreThePouredBeads PROPERTIES TIMEOUT 300
                       ENVIRONMENT OMP_NUM_THREADS=1)
endif()
