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
# -fno-math-errno lets sqrt inline as one instruction; -ffp-contract=off forbids fused multiply-adds, so
# neither the instruction set chosen below nor the optimisation level changes a result (SIMD lanes and
# unoptimised code round like optimised scalar code). Both apply to every build type: a Debug, RelWithDebInfo
# or sanitizer build computes the bits of the Release build (tests/sanitize/run.sh checks it on the demo).
set(PHISTAR_FP_FLAGS -fno-math-errno -ffp-contract=off)
add_compile_options(${PHISTAR_FP_FLAGS})
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
string(TOUPPER "${CMAKE_BUILD_TYPE}" _phistar_type)
foreach(_flags IN ITEMS "${CMAKE_CXX_FLAGS}" "${CMAKE_CXX_FLAGS_${_phistar_type}}")
  if(_flags MATCHES "(-ffast-math|-Ofast|-funsafe-math-optimizations|-fassociative-math|-freciprocal-math|-ffinite-math-only|-fno-honor-nans|-fno-honor-infinities|-fno-signed-zeros|-ffp-contract=fast|-ffp-contract=on)")
    message(FATAL_ERROR "phistar: '${CMAKE_MATCH_1}' in the compiler flags breaks the bitwise-reproducibility "
                        "contract (IEEE arithmetic, no contraction); remove it")
  endif()
endforeach()
# The force kernel is written for SIMD (engine/dem/contact_forces.cpp); build for the machine that runs it, as
# cluster codes do. Set PHISTAR_ARCH to a -march value (x86-64-v3, ...) for another target, or to "" for the
# compiler's default.
set(PHISTAR_ARCH "native" CACHE STRING "value of -march for every target (empty: the compiler's default)")
if(PHISTAR_ARCH)
  add_compile_options(-march=${PHISTAR_ARCH})
endif()

# Warnings for every target of the project (tests and benchmarks included); the test command of README.md
# turns them into errors, so a warning fails CI.
option(PHISTAR_WERROR "Treat compiler warnings as errors" OFF)
add_compile_options(-Wall -Wextra -Wshadow)
if(PHISTAR_WERROR)
  add_compile_options(-Werror)
endif()

# AddressSanitizer and UndefinedBehaviorSanitizer on every target; any finding stops the program
# (tests/sanitize/run.sh builds and runs the tests this way, as CI does).
option(PHISTAR_SANITIZE "Build with -fsanitize=address,undefined (every finding is fatal)" OFF)
if(PHISTAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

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
