find_package(Catch2 2 REQUIRED CONFIG)
include(Catch)
# Catch2's main is compiled once; tests/support/ holds the shared helpers (data paths,
# the finite-difference gradient check).
file(GLOB support_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
add_library(tclvm_test_support STATIC ${support_srcs})
target_include_directories(tclvm_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# lib/'s header-only helpers (util/text_cursor.h for the JSON reader); nothing of lib/ is linked.
target_include_directories(tclvm_test_support PRIVATE "${PROJECT_SOURCE_DIR}/lib")
target_link_libraries(tclvm_test_support PUBLIC Catch2::Catch2 Eigen3::Eigen)
target_compile_definitions(tclvm_test_support PUBLIC TCLVM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           TCLVM_TEST_CACHE_HOME="${PROJECT_BINARY_DIR}/test-cache")

# One test executable per module: tests/<module>/*.cpp -> test_<module>.
file(GLOB module_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS module_dirs)
  get_filename_component(module "${dir}" NAME)
  if(NOT IS_DIRECTORY "${dir}" OR module STREQUAL "support" OR module STREQUAL "fixtures" OR module STREQUAL "fuzz"
     OR module STREQUAL "mpi" OR (module STREQUAL "parallel" AND NOT TCLVM_MPI))
    continue()
  endif()
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS "${dir}/*.cpp")
  if(NOT srcs)
    continue()
  endif()
  add_executable(test_${module} ${srcs})
  # A module's tests link that module alone, so one module's unfinished work never
  # stops another's tests from building; tests of tools/experiments link everything.
  if(TARGET tclvm_${module})
    target_link_libraries(test_${module} PRIVATE tclvm_test_support tclvm_${module})
  else()
    target_link_libraries(test_${module} PRIVATE tclvm_test_support tclvm_all)
  endif()
  # A test that cannot run here (no CMU data, no OpenCL device, no numpy) prints the marker
  # of tests/support/skip.h; CTest then reports it as skipped instead of passed.
  catch_discover_tests(test_${module} WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    PROPERTIES ENVIRONMENT "TCLVM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
               SKIP_REGULAR_EXPRESSION "TCLVM_TEST_SKIPPED"
               # A name CTest cannot pass back to Catch (it splits at ';') matches no test
               # case, and Catch then exits 0: that must fail, not pass unseen.
               FAIL_REGULAR_EXPRESSION "No test cases matched")
endforeach()

# tests/priors also test the Gaussian and GPDM prior terms, which live in tclvm_model.
if(TARGET test_priors)
  target_link_libraries(test_priors PRIVATE tclvm_model)
endif()

# tests/tools run the built `tclvm` binary.
if(TARGET test_tools)
  target_compile_definitions(test_tools PRIVATE TCLVM_BINARY="$<TARGET_FILE:tclvm>"
    TCLVM_DRIVERS_DIR="$<TARGET_FILE_DIR:missing_data>")
  # test_cli_main checks every driver's flags too.
  add_dependencies(test_tools tclvm missing_data crossval inducing_sweep figures bench_fitc bench_terms bench_covariance)
endif()

# tests/explorer run `tclvm explore` and `tclvm view` through the binary, as tests/tools do.
if(TARGET test_explorer)
  # The page's kernel export (test_page_kernels.cpp feeds it to the page's gp.js).
  target_sources(test_explorer PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/tools/run_tclvm.cpp"
                 "${PROJECT_SOURCE_DIR}/tools/page_kernel.cpp" "${PROJECT_SOURCE_DIR}/tools/json_text.cpp")
  target_include_directories(test_explorer PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/tools" "${PROJECT_SOURCE_DIR}/tools")
  target_compile_definitions(test_explorer PRIVATE TCLVM_BINARY="$<TARGET_FILE:tclvm>")
  add_dependencies(test_explorer tclvm)
endif()

# tests/experiments run the built drivers and unit-test experiments/common.
if(TARGET test_experiments)
  target_link_libraries(test_experiments PRIVATE tclvm_experiment_common)
  add_dependencies(test_experiments missing_data crossval)
endif()

# tests/mpi: training split by rows across MPI ranks, each test an `mpirun` on this machine.
# The flags are Open MPI's (Debian's): ranks on one host talk through shared memory
# (btl self,vader), more ranks than cores are allowed (a CI container has 2), and root
# may run them (CI runs as root) through the two OMPI_ALLOW_RUN_AS_ROOT variables.
set(mpi_tests mpi_agreement_np2 mpi_agreement_np3 mpi_train_cli mpi_abort)
if(TCLVM_MPI)
  add_executable(mpi_agreement mpi/mpi_agreement.cpp)
  target_link_libraries(mpi_agreement PRIVATE tclvm_all tclvm_parallel)
  set(mpirun ${MPIEXEC_EXECUTABLE} --oversubscribe --mca btl self,vader ${MPIEXEC_NUMPROC_FLAG})
  foreach(np 2 3)
    add_test(NAME mpi_agreement_np${np} COMMAND ${mpirun} ${np} $<TARGET_FILE:mpi_agreement>)
  endforeach()
  string(REPLACE ";" " " mpirun_words "${mpirun}")  # one argument, split by the script
  add_test(NAME mpi_train_cli COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/mpi/train_cli.sh" $<TARGET_FILE:tclvm> "${mpirun_words}")
  # A rank's non-numerical error ends the job (MpiWorld::abort), naming the rank.
  add_executable(mpi_abort mpi/mpi_abort.cpp)
  target_link_libraries(mpi_abort PRIVATE tclvm_all tclvm_parallel)
  add_test(NAME mpi_abort COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/mpi/abort.sh" $<TARGET_FILE:mpi_abort> "${mpirun_words}")
  set(mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 TCLVM_DEVICE=cpu)
  if(TCLVM_SANITIZE)
    # Every rank reports ~120 kB kept by Open MPI at exit (ompi_op_base_op_select among the
    # frames it can name; most frames lie in MCA components unloaded at MPI_Finalize, which
    # LeakSanitizer cannot name, so no suppression can match them), none from tclvm's frames.
    # Leaks are not checked in these processes; memory errors and UB still are.
    list(APPEND mpi_env "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(${mpi_tests} PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "TCLVM_TEST_SKIPPED"
    ENVIRONMENT "${mpi_env}")
else()
  foreach(t IN LISTS mpi_tests)
    add_test(NAME ${t} COMMAND ${CMAKE_COMMAND} -E echo "TCLVM_TEST_SKIPPED: built without MPI (TCLVM_MPI off, or CMake found no MPI)")
    set_tests_properties(${t} PROPERTIES SKIP_REGULAR_EXPRESSION "TCLVM_TEST_SKIPPED")
  endforeach()
  # What such a build does under mpirun instead: refuse, saying so.
  add_test(NAME mpi_refused_without_mpi COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/mpi/without_mpi.sh" $<TARGET_FILE:tclvm>)
  set_tests_properties(mpi_refused_without_mpi PROPERTIES TIMEOUT 120)
endif()

# tests/readme: every command line the README shows runs a program of this build and
# passes only flags that program's --help lists (run as the README says, with whatever
# `python3` comes first on PATH for the Python tools: they must find numpy themselves).
find_program(readme_python python3 REQUIRED)
add_test(NAME readme_commands
         COMMAND ${readme_python} "${CMAKE_CURRENT_SOURCE_DIR}/readme/check_commands.py"
                 "${PROJECT_SOURCE_DIR}/README.md" "${PROJECT_BINARY_DIR}")
set_tests_properties(readme_commands PROPERTIES TIMEOUT 300)
if(TCLVM_SANITIZE)
  # The README's Python commands import the instrumented extension (CMakeLists.txt says why).
  set_tests_properties(readme_commands PROPERTIES ENVIRONMENT "${TCLVM_SANITIZED_PYTHON_ENV}")
endif()
