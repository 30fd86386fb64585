cmake_minimum_required(VERSION 3.24)
project(Siloscope VERSION 0.1.0 DESCRIPTION "DEM silo columns against Janssen-type continuum theory"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SILOSCOPE_NATIVE "Tune for this machine's CPU (-march=native); results stay reproducible per machine" OFF)
add_compile_options(-Wall -Wextra -Wpedantic)
if(SILOSCOPE_NATIVE)
  add_compile_options(-march=native)
endif()
# AddressSanitizer and UndefinedBehaviorSanitizer over the whole suite (scripts/setup.sh sanitize,
# its own build folder). Every UB report is fatal, so a finding fails its test.
option(SILOSCOPE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SILOSCOPE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (tests/fuzz, scripts/fuzz.sh): clang only, a build folder of their own. The
# libraries get the fuzzer's coverage instrumentation and both sanitizers; the targets link
# libFuzzer's main.
option(SILOSCOPE_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(SILOSCOPE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SILOSCOPE_FUZZ needs clang: configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian package found by its own CMake config or CMake's module.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(GSL REQUIRED)
set(HDF5_PREFER_PARALLEL OFF)
# Debian's shared libhdf5 loads ~30 libraries for its read-only S3 driver (curl, TLS, Kerberos,
# LDAP: 5.4 MB of resident memory, 280 bytes per particle at N = 20000) that Siloscope never
# uses. Linked statically (libhdf5-dev ships libhdf5.a), only the parts used come in.
option(SILOSCOPE_STATIC_HDF5 "Link HDF5 statically (fewer libraries loaded, less memory)" ON)
set(HDF5_USE_STATIC_LIBRARIES ${SILOSCOPE_STATIC_HDF5})
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(toml11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# xxHash (libxxhash-dev) has no CMake config: its header and library are found directly.
find_path(XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(XXHASH_LIBRARY xxhash REQUIRED)
add_library(xxHash::xxhash UNKNOWN IMPORTED)
set_target_properties(xxHash::xxhash PROPERTIES IMPORTED_LOCATION "${XXHASH_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${XXHASH_INCLUDE_DIR}")
# libgomp and the C++ runtime linked into dem statically, like HDF5 above: of the shared ones a
# process keeps ~1.2 MB resident (60 bytes per particle at N = 20000) for the parts it never calls.
option(SILOSCOPE_STATIC_RUNTIME "Link libgomp, libstdc++ and libgcc into dem statically (less memory)" ON)
# (Not under the sanitizers: their runtimes intercept the shared C++ runtime's allocations.)
if(SILOSCOPE_SANITIZE OR SILOSCOPE_FUZZ)
  set(SILOSCOPE_STATIC_RUNTIME OFF)
endif()
if(SILOSCOPE_STATIC_RUNTIME AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgomp.a
                  OUTPUT_VARIABLE siloscope_libgomp_static OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(IS_ABSOLUTE "${siloscope_libgomp_static}" AND EXISTS "${siloscope_libgomp_static}")
    find_package(Threads REQUIRED)
    set_property(TARGET OpenMP::OpenMP_CXX PROPERTY INTERFACE_LINK_LIBRARIES
                 "${siloscope_libgomp_static}" Threads::Threads)
  endif()
endif()
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

add_subdirectory(continuum)
add_subdirectory(dem)
add_subdirectory(compare)

enable_testing()
include(GoogleTest)
add_subdirectory(tests)
if(NOT SILOSCOPE_SANITIZE AND NOT SILOSCOPE_FUZZ)
  # (A sanitized extension module would need the sanitizer runtime preloaded into python.)
  add_subdirectory(python)
endif()
if(SILOSCOPE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
# (Benchmarks measure the release build: not built under the sanitizers or the fuzzer.)
if(benchmark_FOUND AND NOT SILOSCOPE_SANITIZE AND NOT SILOSCOPE_FUZZ)
  add_subdirectory(bench)
endif()
