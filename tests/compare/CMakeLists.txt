# compare_tests: fit recovery on closed-form profiles, uncertainty coverage, statistics, bad input;
# range parsing, the case cache (fake dem), a tiny real sweep (2 x 100-bead dem runs), and the
# verdict on synthetic seed ensembles with known answers.
add_executable(compare_tests
  bound_transform_test.cpp
  cache_test.cpp
  cli_test.cpp
  signal_test.cpp
  coverage_test.cpp
  fault_test.cpp
  fit_test.cpp
  html_report_test.cpp
  paper_claims_test.cpp
  paper_plan_test.cpp
  profile_file_test.cpp
  range_test.cpp
  reference_study_test.cpp
  statistics_test.cpp
  verdict_test.cpp
  sweep_test.cpp
)
target_link_libraries(compare_tests PRIVATE Siloscope::compare GTest::gtest_main)
target_include_directories(compare_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
# The fake dem's run files: what identifies a run, nothing simulated.
add_executable(fake_run_file fake_run_file.cpp)
target_link_libraries(fake_run_file PRIVATE Siloscope::dem)
target_compile_definitions(compare_tests PRIVATE SILOSCOPE_DEM_EXECUTABLE="$<TARGET_FILE:dem>"
                           SILOSCOPE_COMPARE_EXECUTABLE="$<TARGET_FILE:compare>"
                           SILOSCOPE_FAKE_RUN_FILE="$<TARGET_FILE:fake_run_file>"
                           SILOSCOPE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                           SILOSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(compare_tests dem compare fake_run_file)
gtest_discover_tests(compare_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# compare --report's page in headless Chromium (Debian's chromium, installed by scripts/setup.sh):
# the screenshot is not blank, every figure has a size, the console stays silent.
add_test(NAME compare.HtmlReport.RendersInChromium
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_render_test.py
                 $<TARGET_FILE:compare> ${PROJECT_SOURCE_DIR}/tests/data)
set_tests_properties(compare.HtmlReport.RendersInChromium PROPERTIES TIMEOUT 300)

# slurm_tests: compare --executor slurm through a real Slurm (scripts/slurm-local.sh); the tests
# share the cluster's CPUs and run one at a time.
add_executable(slurm_tests slurm_test.cpp)
target_link_libraries(slurm_tests PRIVATE Siloscope::compare GTest::gtest_main)
target_compile_definitions(slurm_tests PRIVATE SILOSCOPE_DEM_EXECUTABLE="$<TARGET_FILE:dem>"
                           SILOSCOPE_COMPARE_EXECUTABLE="$<TARGET_FILE:compare>"
                           SILOSCOPE_FAKE_RUN_FILE="$<TARGET_FILE:fake_run_file>")
add_dependencies(slurm_tests dem compare fake_run_file)
gtest_discover_tests(slurm_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RESOURCE_LOCK slurm)
