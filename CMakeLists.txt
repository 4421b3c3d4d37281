# SPDX-License-Identifier: MIT
# phistar — maximum random packing fraction of sphere mixtures.
# Top level: project, options, dependencies; sources live in the module folders.
cmake_minimum_required(VERSION 3.25)
project(phistar VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# No -ffast-math: the event-driven stage and the bitwise-reproducibility contract need IEEE semantics.
# -fno-math-errno lets sqrt inline as one instruction; it changes no result.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG -fno-math-errno")

option(PHISTAR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PHISTAR_BUILD_BENCH "Build the benchmarks in bench/" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PhistarDependencies)
include(PhistarTesting)

add_subdirectory(engine)
add_subdirectory(decomposition)
add_subdirectory(io)
add_subdirectory(app)
if(PHISTAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PHISTAR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
