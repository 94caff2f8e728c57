cmake_minimum_required(VERSION 3.25)
project(tdk VERSION 0.1.0 LANGUAGES CXX DESCRIPTION "Transplanter Design Kit")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TDK_WERROR "Treat warnings as errors" OFF)
option(TDK_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(TDK_BUILD_TESTS "Build the test suite" ON)
option(TDK_BUILD_BENCH "Build the Google Benchmark programs in bench/" OFF)
option(TDK_WITH_MPI "tdk sweep --mpi with OpenMPI, when found" ON)
option(TDK_NATIVE "Add -march=native (benchmarks only; the default build is portable)" OFF)
option(TDK_FUZZ "Build the libFuzzer program tests/fuzz (clang only; ASan + UBSan + coverage; the asan preset)" OFF)

include(cmake/TdkWarnings.cmake)

# A compiler cache where one is installed (`./dev deps` installs ccache). No object holds the path of
# its clone (the tests find the tree at run time), so two clones of one commit share hits when ccache's
# base_dir covers them (.ci/run sets CCACHE_BASEDIR to its clone); a cold cache builds the same objects.
option(TDK_CCACHE "Use ccache as the compiler launcher when it is installed" ON)
if(TDK_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(TDK_CCACHE_PROGRAM ccache)
  if(TDK_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${TDK_CCACHE_PROGRAM})
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(NLopt REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
# Open CASCADE (LGPL-2.1 with exception, linked dynamically) for the STEP and STL solids. Optional:
# without it tdk builds and the CAD writers that need it report that they are not available.
option(TDK_WITH_OCCT "STEP/STL solids through Open CASCADE (ON when found)" ON)
if(TDK_WITH_OCCT)
  find_package(OpenCASCADE QUIET COMPONENTS FoundationClasses ModelingData ModelingAlgorithms Visualization ApplicationFramework DataExchange)
  if(NOT OpenCASCADE_FOUND)
    message(STATUS "Open CASCADE not found: STEP/STL solids disabled")
    set(TDK_WITH_OCCT OFF)
  endif()
endif()
find_package(TBB REQUIRED)

# Git revision for run.json provenance (configure time; "unknown" outside a checkout).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE TDK_GIT_REV OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT TDK_GIT_REV)
  set(TDK_GIT_REV "unknown")
endif()
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/tdk/version.hpp @ONLY)

add_subdirectory(src)
add_subdirectory(apps/tdk)

if(TDK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TDK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TDK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
# The Python package `import tdk` (python/; skipped when pybind11 is absent or under TDK_SANITIZE).
option(TDK_PYTHON "Build the Python package tdk (pybind11) when pybind11 is found" ON)
if(TDK_PYTHON)
  add_subdirectory(python)
endif()
