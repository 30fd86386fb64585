# compare: fitting continuum models to measured profiles (GSL nonlinear least squares) and the
# statistics of a comparison (the core), and the sweep machinery of the `compare` CLI on top of it:
# DEM cases run through the dem CLI and cached, seed ensembles, tables, HDF5 summary, plots.
# The fitting core knows profiles and continuum models only (no dem): the Python module links it.
add_library(siloscope_compare_core
  src/bound_transform.cpp
  src/fit.cpp
  src/profile_data.cpp
  src/statistics.cpp
)
add_library(Siloscope::compare_core ALIAS siloscope_compare_core)
target_include_directories(siloscope_compare_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(siloscope_compare_core PUBLIC cxx_std_20)
target_link_libraries(siloscope_compare_core PUBLIC Siloscope::continuum PRIVATE GSL::gsl)
set_target_properties(siloscope_compare_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(siloscope_compare
  src/analysis.cpp
  src/verdict.cpp
  src/case_cache.cpp
  src/default_scenario.cpp
  src/ensemble.cpp
  src/html_report.cpp
  src/job_runner.cpp
  src/local_executor.cpp
  src/paper_claims.cpp
  src/paper_figures.cpp
  src/paper_plan.cpp
  src/paper_run.cpp
  src/pipeline.cpp
  src/plots.cpp
  src/profile_file.cpp
  src/range.cpp
  src/report.cpp
  src/report_svg.cpp
  src/slurm_executor.cpp
  src/sweep.cpp
)
add_library(Siloscope::compare ALIAS siloscope_compare)
target_include_directories(siloscope_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(siloscope_compare PUBLIC cxx_std_20)
target_link_libraries(siloscope_compare PUBLIC Siloscope::compare_core Siloscope::continuum Siloscope::run_file
                      Siloscope::dem_scenario
                      PRIVATE GSL::gsl toml11::toml11 xxHash::xxhash)

add_executable(compare app/main.cpp app/paper_command.cpp)
target_link_libraries(compare PRIVATE Siloscope::compare CLI11::CLI11)

# The reduced-scale study's Fig. 5 table, embedded so that the default sweep can state where its
# verdicts agree with it (reference_study.cpp); re-embedded whenever the committed table changes.
set(SILOSCOPE_REFERENCE_TABLE ${PROJECT_SOURCE_DIR}/data/paper/reduced/fig5/table.csv)
if(EXISTS ${SILOSCOPE_REFERENCE_TABLE})
  file(READ ${SILOSCOPE_REFERENCE_TABLE} SILOSCOPE_REFERENCE_TABLE_TEXT)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SILOSCOPE_REFERENCE_TABLE})
else()
  set(SILOSCOPE_REFERENCE_TABLE_TEXT "")
endif()
configure_file(src/reference_table.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/reference_table.cpp @ONLY)
target_sources(siloscope_compare PRIVATE src/reference_study.cpp
                                         ${CMAKE_CURRENT_BINARY_DIR}/reference_table.cpp)
