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
# Sanitizers (docs in README "Robustness"): ASan + UBSan on everything, the suite runs under
# them; any report fails its test (no recovery from UBSan).
option(TCLVM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# libFuzzer harnesses in tests/fuzz (clang only): every library is built with the fuzzer's
# coverage instrumentation and ASan + UBSan; tests/fuzz/run.sh configures and runs them.
option(TCLVM_FUZZ "Build the libFuzzer harnesses of tests/fuzz (needs clang)" OFF)
if(TCLVM_SANITIZE OR TCLVM_FUZZ)
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${sanitizers})
  add_link_options(${sanitizers})
endif()
# The sanitized suite's build: -O1 (after the Release -O3 on the command line, so it wins)
# compiles the Eigen-heavy sources in about half the time of -O3 with the instrumentation,
# and line tables (-g1, far cheaper than -g) let each frame of a report name file and line.
if(TCLVM_SANITIZE)
  add_compile_options(-O1 -g1)
  # An interpreter that is not instrumented (python3 running the extension: python/ and
  # the README's Python commands in tests/readme) needs the ASan runtime first (LD_PRELOAD),
  # and libstdc++ with it: the interpreter does not link libstdc++, so when ASan starts it
  # finds no __cxa_throw to intercept, and the first C++ exception the extension threw
  # (every refused input) aborted with "CHECK failed ... real___cxa_throw". Python frees
  # little at exit by design, so such processes run with leaks unchecked.
  set(preload "")
  foreach(lib asan stdc++)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${lib}.so
                    OUTPUT_VARIABLE runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND preload "${runtime}")
  endforeach()
  list(JOIN preload ":" preload)
  set(TCLVM_SANITIZED_PYTHON_ENV "LD_PRELOAD=${preload}" "ASAN_OPTIONS=detect_leaks=0")
endif()
if(TCLVM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TCLVM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# GCC 12 reports false -Wmaybe-uninitialized inside its own AVX-512 intrinsics under Eigen.
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized)
endif()
# The static module libraries also go into the Python extension (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# The chosen stack, each through its own CMake package (or CMake's module for OpenCL).
set(CL_TARGET_OPENCL_VERSION 120)
find_package(OpenCL REQUIRED)
find_package(CLBlast REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(NLopt REQUIRED CONFIG PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx NO_DEFAULT_PATH)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
# MPI is optional: with it, `mpirun -np P tclvm train ...` splits training by rows across
# P processes (lib/parallel, README "Many machines (MPI)"); without it tclvm is unchanged.
find_package(MPI COMPONENTS CXX)
include(CMakeDependentOption)
cmake_dependent_option(TCLVM_MPI "Data-parallel training over MPI (lib/parallel)" ON "MPI_CXX_FOUND" OFF)

include(cmake/EmbedKernels.cmake)

enable_testing()
add_subdirectory(lib)
tclvm_instrument_for_coverage(lib)
add_subdirectory(tools)
add_subdirectory(experiments)
# `pip install .` (pyproject.toml) builds the Python module alone, without Catch2 and tests.
option(TCLVM_TESTS "Build the test suite" ON)
if(TCLVM_TESTS)
  add_subdirectory(tests)
endif()
if(TCLVM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(python)
