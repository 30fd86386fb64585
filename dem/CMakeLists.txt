add_library(siloscope_dem
  src/neighbor_list.cpp
  src/simulation.cpp
  src/force_step.cpp
  src/scenario.cpp
  src/pour.cpp
  src/measure.cpp
  src/protocol.cpp
  src/hdf5_file.cpp
  src/run_file.cpp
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
target_link_libraries(siloscope_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX ${HDF5_C_LIBRARIES}
                      PRIVATE toml11::toml11)

add_executable(dem app/main.cpp)
target_link_libraries(dem PRIVATE Siloscope::dem CLI11::CLI11)
if(SILOSCOPE_STATIC_RUNTIME AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # (Only dem: the tests share libstdc++ with the shared GoogleTest, so they keep the shared one.)
  target_link_options(dem PRIVATE -static-libstdc++ -static-libgcc -Wl,--gc-sections)
endif()
