# compare_tests: fit recovery on closed-form profiles, uncertainty coverage, statistics, bad input;
# range parsing, the case cache (fake dem), a tiny real sweep (2 x 100-bead dem runs), and the
# verdict on synthetic seed ensembles with known answers.
add_executable(compare_tests
  bound_transform_test.cpp
  cache_test.cpp
  coverage_test.cpp
  fit_test.cpp
  profile_file_test.cpp
  range_test.cpp
  statistics_test.cpp
  verdict_test.cpp
  sweep_test.cpp
)
target_link_libraries(compare_tests PRIVATE Siloscope::compare GTest::gtest_main)
target_compile_definitions(compare_tests PRIVATE SILOSCOPE_DEM_EXECUTABLE="$<TARGET_FILE:dem>"
                           SILOSCOPE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                           SILOSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(compare_tests dem)
gtest_discover_tests(compare_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
