cmake_minimum_required(VERSION 3.25)
project(cfddem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release: -O3, assertions off; no -ffast-math (IEEE semantics: a run is reproducible bit
# for bit from its config and seed).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Instruction set. Default: the compiler's portable baseline (x86-64 here), with AVX2 vectors
# where the building machine has them (CFDDEM_SIMD below; the same bits either way).
# CFDDEM_ARCH picks another -march, e.g. native or
# x86-64-v3 (AVX2 + FMA): faster on machines that have it, and a different floating-point
# rounding (fused multiply-adds), so results differ from a portable build at round-off.
set(CFDDEM_ARCH "" CACHE STRING "-march for every target (empty: the compiler's portable default)")
# CFDDEM_SIMD (when CFDDEM_ARCH is empty): auto (the default) adds AVX2 vectors when the
# building machine has them, avx2 always, none never. AVX2 comes without FMA (-mno-fma): the
# same IEEE operations per value as the portable build, only four doubles per instruction
# instead of two, so the results are the same bits (fluid_bench fingerprints, the suite) and
# a checkpoint moves between the two builds. A binary built with AVX2 stops at start-up with
# a message on a CPU without it (common/src/CpuCheck.cpp).
set(CFDDEM_SIMD "auto" CACHE STRING "auto | avx2 | none: AVX2 vectors without FMA when CFDDEM_ARCH is empty")
set_property(CACHE CFDDEM_SIMD PROPERTY STRINGS auto avx2 none)
set(CFDDEM_USE_AVX2 OFF)
if(CFDDEM_ARCH)
  message(STATUS "cfddem: -march=${CFDDEM_ARCH}")
  add_compile_options(-march=${CFDDEM_ARCH})
elseif(CFDDEM_SIMD STREQUAL "avx2")
  set(CFDDEM_USE_AVX2 ON)
elseif(CFDDEM_SIMD STREQUAL "auto")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    include(CheckCXXSourceRuns)
    check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") ? 0 : 1; }"
                          CFDDEM_BUILD_CPU_HAS_AVX2)
    if(CFDDEM_BUILD_CPU_HAS_AVX2)
      set(CFDDEM_USE_AVX2 ON)
    endif()
  endif()
elseif(NOT CFDDEM_SIMD STREQUAL "none")
  message(FATAL_ERROR "CFDDEM_SIMD=${CFDDEM_SIMD}: expected auto, avx2 or none")
endif()
if(CFDDEM_USE_AVX2)
  message(STATUS "cfddem: portable instruction set with AVX2 vectors, no FMA (CFDDEM_SIMD=none for the baseline)")
  add_compile_options(-mavx2 -mno-fma)
  # The start-up check, built for the baseline and linked into every target below.
  add_library(cfddem_cpucheck OBJECT common/src/CpuCheck.cpp)
  target_compile_options(cfddem_cpucheck PRIVATE -mno-avx2 -mno-avx)
  link_libraries(cfddem_cpucheck)
elseif(NOT CFDDEM_ARCH)
  message(STATUS "cfddem: portable instruction set (CFDDEM_SIMD=${CFDDEM_SIMD}; CFDDEM_ARCH=native for this machine's)")
endif()

option(CFDDEM_BUILD_TESTS "Build the test suite" ON)
option(CFDDEM_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(CFDDEM_BUILD_FUZZERS "Build libFuzzer targets with clang (sub-build)" ON)
option(CFDDEM_TSAN_SUBBUILD "This build is the ThreadSanitizer sub-build of the suite" OFF)

find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZMQ REQUIRED IMPORTED_TARGET libzmq)
find_package(cppzmq REQUIRED)
find_package(Protobuf REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # plots (libcairo2-dev)

add_library(cfddem_warnings INTERFACE)
target_compile_options(cfddem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

add_subdirectory(common)
add_subdirectory(models)
add_subdirectory(protocol)
add_subdirectory(dem_service)
add_subdirectory(fluid_service)
add_subdirectory(orchestrator)
add_subdirectory(verification)

# LIGGGHTS (libliggghts-dev, built with Open MPI): the optional dem_liggghts service.
find_path(LIGGGHTS_PREFIX_INCLUDE liggghts/fix_external.h)
find_library(LIGGGHTS_LIBRARY liggghts)
find_package(MPI QUIET COMPONENTS CXX)
if(LIGGGHTS_PREFIX_INCLUDE AND LIGGGHTS_LIBRARY AND MPI_CXX_FOUND)
  set(LIGGGHTS_INCLUDE_DIR ${LIGGGHTS_PREFIX_INCLUDE}/liggghts)
  message(STATUS "cfddem: LIGGGHTS found (${LIGGGHTS_LIBRARY}): building dem_liggghts")
  set(CFDDEM_HAVE_LIGGGHTS ON)
  add_subdirectory(dem_liggghts)
else()
  message(STATUS "cfddem: LIGGGHTS not found: dem_liggghts is not built (scripts/install_deps.sh installs it)")
  set(CFDDEM_HAVE_LIGGGHTS OFF)
endif()

if(CFDDEM_BUILD_TESTS OR CFDDEM_BUILD_BENCHMARKS)
  add_subdirectory(tests/mocks)
endif()
if(CFDDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(CFDDEM_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  add_subdirectory(bench)
endif()
