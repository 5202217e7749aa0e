cmake_minimum_required(VERSION 3.25)
project(aerofrac VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(AEROFRAC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The release binary is built on the machine that runs it (README's first command), so it is
# tuned for it: the pair pass of contacts.hpp vectorises with gathers (AVX-512 or AVX2). Grain and
# explicit-gas results are bitwise those of a portable build (correctly rounded vector sqrt and
# division, no contraction); OFF for a binary to copy to other machines.
option(AEROFRAC_NATIVE "Tune for the build machine (-march=native)" ON)
option(AEROFRAC_TESTS "Build the tests" ON)
option(AEROFRAC_BENCH "Build the Google Benchmark micro-benchmarks (bench/micro)" ON)
# The physics alone (core, grains, gas, coupling, scene, io) and its tests: no renderer, analysis
# or command line, so neither OSMesa, FreeType, libpng, FFTW, CLI11 nor fmt is needed (a
# machine or a sanitizer/profiler build that only exercises the physics).
option(AEROFRAC_LIBS_ONLY "Build only the physics libraries and tests/physics" OFF)

# Bitwise determinism: no fused multiply-add contraction that could differ between code paths
# (Box2D does the same). Every loop must give the same bits whatever the thread count.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -ffp-contract=off -fno-fast-math -fno-math-errno -fno-trapping-math)
if(AEROFRAC_NATIVE)
  add_compile_options(-march=native)
endif()
# Eigen's vectorised sqrt is an rsqrt estimate refined by Newton steps unless told otherwise:
# keep IEEE square roots, so a wider vector unit does not change the preconditioner.
add_compile_definitions(EIGEN_FAST_MATH=0)
# AEROFRAC_UBSAN_SKIP: UndefinedBehaviorSanitizer checks left out (a comma list, for example
# "null,alignment"); empty runs them all. CI skips the pointer checks that double the compile time
# (.ci/run says which and why).
set(AEROFRAC_UBSAN_SKIP "" CACHE STRING "UBSan checks to leave out under AEROFRAC_SANITIZE")
if(AEROFRAC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  if(AEROFRAC_UBSAN_SKIP)
    add_compile_options(-fno-sanitize=${AEROFRAC_UBSAN_SKIP})
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(tomlplusplus REQUIRED CONFIG)
find_package(nlohmann_json 3.9 REQUIRED CONFIG)  # ordered_json
if(NOT AEROFRAC_LIBS_ONLY)
  find_package(PNG REQUIRED)
  find_package(CLI11 REQUIRED CONFIG)
  find_package(fmt REQUIRED CONFIG)
  find_package(Freetype REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
endif()

include_directories(${CMAKE_SOURCE_DIR}/src)

add_subdirectory(src/core)
add_subdirectory(src/grains)
add_subdirectory(src/gas)
add_subdirectory(src/scene)
add_subdirectory(src/domain)
add_subdirectory(src/setup)
add_subdirectory(src/coupling)
add_subdirectory(src/io)
if(NOT AEROFRAC_LIBS_ONLY)
  add_subdirectory(src/render)
  add_subdirectory(src/analysis)
  add_subdirectory(src/figures)
  add_subdirectory(src/sweep)
  add_subdirectory(src/run)
  add_subdirectory(src/tradeoff)
  add_subdirectory(src/benchmarks)
  add_subdirectory(src/app)
endif()

if(AEROFRAC_TESTS)
  find_package(GTest REQUIRED CONFIG)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AEROFRAC_BENCH)
  # Required when asked for: an option that quietly builds nothing hides a missing package
  # (Debian: libbenchmark-dev, in scripts/install-deps); -DAEROFRAC_BENCH=OFF goes without.
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()
