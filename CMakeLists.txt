cmake_minimum_required(VERSION 3.21)
# C is enabled because VTK 9.1's CMake config needs it (its MPI target), and the C API
# consumer test is plain C.
project(fieldcal VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FIELDCAL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI)" OFF)
option(FIELDCAL_BUILD_TESTS "Build the test suite" ON)
option(FIELDCAL_BUILD_GUI "Build the Qt/VTK desktop application" ON)
option(FIELDCAL_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)
option(FIELDCAL_USE_LAPACK "Solve large fits with the system's LAPACK (OpenBLAS on Debian); OFF: Eigen alone" ON)
option(FIELDCAL_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; scripts/fuzz.sh)" OFF)

include(GNUInstallDirs)
include(cmake/Warnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(Threads REQUIRED)
if(FIELDCAL_USE_LAPACK)
  find_package(LAPACK)
  if(NOT LAPACK_FOUND)
    message(FATAL_ERROR "LAPACK not found: install liblapack-dev or libopenblas-dev "
      "(scripts/setup.sh does), or configure with -DFIELDCAL_USE_LAPACK=OFF for an Eigen-only build")
  endif()
endif()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(app/cli)
if(FIELDCAL_BUILD_GUI)
  add_subdirectory(ui)
  add_subdirectory(app/gui)
endif()

include(cmake/Packaging.cmake)

if(FIELDCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# With the tests, tests/CMakeLists.txt adds tests/fuzz (replays, and fuzzers when ON).
if(FIELDCAL_BUILD_FUZZERS AND NOT FIELDCAL_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
