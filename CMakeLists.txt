cmake_minimum_required(VERSION 3.25)
project(tclvm VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the models are numerical and a Debug build is 10-50x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Portable by default: a result must not depend on the CPU that built it (with -march=native
# the q = 3 Table 1 leg error moved by about 0.2 degrees). -DTCLVM_NATIVE=ON is the opt-in
# for speed on one's own machine.
option(TCLVM_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
if(TCLVM_NATIVE)
  add_compile_options(-march=native)
endif()
include(cmake/Coverage.cmake)
# GCC 12 reports false -Wmaybe-uninitialized inside its own AVX-512 intrinsics under Eigen.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-maybe-uninitialized)

# The chosen stack, each through its own CMake package (or CMake's module for OpenCL).
set(CL_TARGET_OPENCL_VERSION 120)
find_package(OpenCL REQUIRED)
find_package(CLBlast REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(NLopt REQUIRED CONFIG PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx NO_DEFAULT_PATH)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)

include(cmake/EmbedKernels.cmake)

enable_testing()
add_subdirectory(lib)
tclvm_instrument_for_coverage(lib)
add_subdirectory(tools)
add_subdirectory(experiments)
add_subdirectory(tests)
