cmake_minimum_required(VERSION 3.21)
project(beamlqr VERSION 0.1.0 DESCRIPTION "LQR decentralization of clamped-clamped beams"
        LANGUAGES CXX)

option(BEAMLQR_BUILD_APPS "Build the beamlqr command line" ON)
option(BEAMLQR_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(BEAMLQR_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ${PROJECT_IS_TOP_LEVEL})
option(BEAMLQR_SANITIZE "Instrument every target with AddressSanitizer and UBSan" OFF)
# AUTO builds the Python module when pybind11 and Python3 (Development, NumPy) are found.
set(BEAMLQR_BUILD_PYTHON AUTO CACHE STRING "Build the Python module: AUTO, ON or OFF")
set_property(CACHE BEAMLQR_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
# AUTO builds the distributed Riccati solver when MPI and ScaLAPACK are found.
set(BEAMLQR_BUILD_DISTRIBUTED AUTO CACHE STRING "Build the MPI + ScaLAPACK solver: AUTO, ON or OFF")
set_property(CACHE BEAMLQR_BUILD_DISTRIBUTED PROPERTY STRINGS AUTO ON OFF)
option(BEAMLQR_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(BeamlqrCompilerCache)
include(BeamlqrDependencies)
include(BeamlqrWarnings)
include(BeamlqrDistributed)

if(BEAMLQR_SANITIZE)
  # Directory-scoped, so it reaches our targets only, never the toolchain-wide flags.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

if(BEAMLQR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BEAMLQR_BUILD_FUZZERS needs clang for libFuzzer, got "
                        "${CMAKE_CXX_COMPILER_ID}: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for the fuzzer and the sanitizers on every target of this build, as above.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

add_subdirectory(lib)
if(BEAMLQR_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(BEAMLQR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BEAMLQR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
# The optional Python module (after enable_testing, which its tests need).
include(BeamlqrPython)
if(BEAMLQR_PYTHON_ENABLED)
  add_subdirectory(python)
endif()
if(BEAMLQR_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
