# Column analysis on plain profiles (free surface, density, M_app(M_fill), momentum balance, seed
# statistics): no engine, no run file, so that compare and the Python module can use it alone.
add_library(siloscope_column_analysis src/column_analysis.cpp)
add_library(Siloscope::column_analysis ALIAS siloscope_column_analysis)
target_include_directories(siloscope_column_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(siloscope_column_analysis PUBLIC cxx_std_20)
set_target_properties(siloscope_column_analysis PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The scenario library: keys, presets, TOML form, validation and the stage names; no engine, so
# that compare resolves scenarios in-process without seeing Simulation.
add_library(siloscope_dem_scenario src/scenario.cpp)
add_library(Siloscope::dem_scenario ALIAS siloscope_dem_scenario)
target_include_directories(siloscope_dem_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(siloscope_dem_scenario PUBLIC cxx_std_20)
target_link_libraries(siloscope_dem_scenario PUBLIC Siloscope::column_analysis Eigen3::Eigen PRIVATE toml11::toml11)

# The run-file reader and the HDF5 layer under it: what the comparison layer links to read runs,
# without the engine (its headers include neither simulation.hpp nor protocol.hpp).
add_library(siloscope_run_file
  src/hdf5_file.cpp
  src/run_file_paths.cpp
  src/run_file_reader.cpp)
add_library(Siloscope::run_file ALIAS siloscope_run_file)
target_include_directories(siloscope_run_file PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(siloscope_run_file SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(siloscope_run_file PUBLIC ${HDF5_C_LIBRARIES})

add_library(siloscope_dem
  src/neighbor_list.cpp
  src/simulation.cpp
  src/force_step.cpp
  src/scenario_simulation.cpp
  src/pour.cpp
  src/measure.cpp
  src/protocol.cpp
  src/run_file_writer.cpp
  src/trajectory.cpp
  src/checkpoint.cpp
  src/sidecars.cpp
  src/frame_spool.cpp
  src/progress.cpp
  src/analysis.cpp
  src/contact_batch.cpp
  src/thread_balance.cpp
  src/packing_import.cpp)
add_library(Siloscope::dem ALIAS siloscope_dem)

# The lane kernel (contact_batch.hpp), compiled once per instruction set and chosen at run time.
# -ffp-contract=off: no fused multiply-add, so that every variant rounds as the scalar law does
# and a run's bits do not depend on the CPU.
set(siloscope_kernel_isas baseline)
# (GCC only: the run-time choice asks __builtin_cpu_supports for "x86-64-v3" and "x86-64-v4",
# which clang 14 does not know; clang builds, such as the fuzz targets', use the baseline kernel.)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND siloscope_kernel_isas avx2 avx512)
  target_compile_definitions(siloscope_dem PRIVATE SILOSCOPE_X86_KERNELS)
endif()
set(siloscope_kernel_flags_avx2 -march=x86-64-v3)
set(siloscope_kernel_flags_avx512 -march=x86-64-v4)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12's own AVX-512 intrinsics trip -Wmaybe-uninitialized (_mm512_undefined_pd, GCC PR 105593).
  list(APPEND siloscope_kernel_flags_avx512 -Wno-maybe-uninitialized)
endif()
foreach(isa IN LISTS siloscope_kernel_isas)
  add_library(siloscope_kernel_${isa} OBJECT src/contact_kernel.cpp)
  target_include_directories(siloscope_kernel_${isa} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(siloscope_kernel_${isa} PRIVATE Eigen3::Eigen)
  target_compile_definitions(siloscope_kernel_${isa} PRIVATE
                             SILOSCOPE_KERNEL_FUNCTION=evaluate_contacts_${isa})
  target_compile_options(siloscope_kernel_${isa} PRIVATE -ffp-contract=off
                         ${siloscope_kernel_flags_${isa}})
  target_sources(siloscope_dem PRIVATE $<TARGET_OBJECTS:siloscope_kernel_${isa}>)
endforeach()
target_include_directories(siloscope_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(siloscope_dem SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(siloscope_dem PUBLIC Siloscope::dem_scenario Siloscope::column_analysis Siloscope::run_file Eigen3::Eigen OpenMP::OpenMP_CXX ${HDF5_C_LIBRARIES}
                      PRIVATE toml11::toml11)

add_executable(dem app/main.cpp)
target_link_libraries(dem PRIVATE Siloscope::dem CLI11::CLI11)
if(SILOSCOPE_STATIC_RUNTIME AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # (Only dem: the tests share libstdc++ with the shared GoogleTest, so they keep the shared one.)
  target_link_options(dem PRIVATE -static-libstdc++ -static-libgcc -Wl,--gc-sections)
endif()
