# libFuzzer targets (SILOSCOPE_FUZZ, clang only; scripts/fuzz.sh builds and runs them). Each feeds
# its input to one parser or reader and aborts on anything but a result or a std::exception (the
# clean error every CLI turns into one line); the sanitizers catch the rest.
foreach(target scenario range run_file packing)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scenario PRIVATE Siloscope::dem)
# (The range parser alone: the compare library and its GSL and continuum parts are not needed.)
target_sources(fuzz_range PRIVATE ${PROJECT_SOURCE_DIR}/compare/src/range.cpp)
target_include_directories(fuzz_range PRIVATE ${PROJECT_SOURCE_DIR}/compare/include)
target_link_libraries(fuzz_run_file PRIVATE Siloscope::dem)
target_link_libraries(fuzz_packing PRIVATE Siloscope::dem)
