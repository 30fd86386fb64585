# compare: fitting continuum models to measured profiles (GSL nonlinear least squares) and the
# statistics of a comparison (the core), and the sweep machinery of the `compare` CLI on top of it:
# DEM cases run through the dem CLI and cached, seed ensembles, tables, HDF5 summary, plots.
add_library(siloscope_compare
  src/analysis.cpp
  src/bound_transform.cpp
  src/case_cache.cpp
  src/default_scenario.cpp
  src/ensemble.cpp
  src/fit.cpp
  src/job_runner.cpp
  src/pipeline.cpp
  src/plots.cpp
  src/profile_data.cpp
  src/range.cpp
  src/report.cpp
  src/statistics.cpp
  src/sweep.cpp
)
add_library(Siloscope::compare ALIAS siloscope_compare)
target_include_directories(siloscope_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(siloscope_compare PUBLIC cxx_std_20)
target_link_libraries(siloscope_compare PUBLIC Siloscope::continuum Siloscope::dem
                      PRIVATE GSL::gsl toml11::toml11 xxHash::xxhash)

add_executable(compare app/main.cpp)
target_link_libraries(compare PRIVATE Siloscope::compare CLI11::CLI11)
