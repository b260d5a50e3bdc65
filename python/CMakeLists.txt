# The Python module `tclvm` (pybind11): python/tclvm/ (pure Python) + the extension
# tclvm._core, laid out in build/python/tclvm so that PYTHONPATH=build/python imports it.
# Optional: without Python's headers or pybind11 the rest of tclvm builds as before.
#
# Debian's /usr/bin/python3 is the default interpreter: it is the one python3-numpy and
# python3-pybind11 serve, while a pyenv/venv python3 first on PATH may lack numpy.
# -DPython3_EXECUTABLE=... chooses another (scikit-build-core passes the one pip runs).
if(NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
elseif(DEFINED Python_EXECUTABLE AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE "${Python_EXECUTABLE}")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "tclvm: Python module skipped (needs Python 3 headers and pybind11: "
                 "apt-get install python3-dev pybind11-dev)")
  return()
endif()
message(STATUS "tclvm: Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

file(GLOB binding_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
pybind11_add_module(tclvm_python MODULE ${binding_srcs})
set_target_properties(tclvm_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/tclvm")
target_link_libraries(tclvm_python PRIVATE tclvm_all tclvm_experiment_common)
target_compile_definitions(tclvm_python PRIVATE TCLVM_VERSION="${PROJECT_VERSION}")

# The pure-Python part beside the extension in the build tree: each file copied whenever it
# changes (a POST_BUILD copy ran only when the extension relinked, so an edited .py alone
# left the build tree's copy stale).
file(GLOB package_py CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tclvm/*.py")
set(package_py_built "")
foreach(py IN LISTS package_py)
  get_filename_component(name "${py}" NAME)
  set(built "${CMAKE_CURRENT_BINARY_DIR}/tclvm/${name}")
  add_custom_command(OUTPUT "${built}" COMMAND ${CMAKE_COMMAND} -E copy "${py}" "${built}" DEPENDS "${py}" VERBATIM)
  list(APPEND package_py_built "${built}")
endforeach()
add_custom_target(tclvm_python_package ALL DEPENDS ${package_py_built})
add_dependencies(tclvm_python tclvm_python_package)
# pip install . (scikit-build-core): the extension goes beside the package's .py files.
install(TARGETS tclvm_python LIBRARY DESTINATION tclvm COMPONENT python)

# tests/python with pytest, as one ctest test per file; skipped (ctest code 77) when the
# interpreter lacks pytest or numpy.
if(TCLVM_TESTS)
  file(GLOB python_tests CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/python/test_*.py")
  set(python_test_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "TCLVM_BINARY=$<TARGET_FILE:tclvm>"
      "TCLVM_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "TCLVM_DEVICE=cpu" "XDG_CACHE_HOME=${PROJECT_BINARY_DIR}/test-cache")
  # A sanitized build's interpreter needs the ASan runtime preloaded (CMakeLists.txt);
  # memory errors and UB are still checked, leaks not.
  list(APPEND python_test_env ${TCLVM_SANITIZED_PYTHON_ENV})
  foreach(t IN LISTS python_tests)
    get_filename_component(name "${t}" NAME_WE)
    add_test(NAME python_${name}
             COMMAND ${Python3_EXECUTABLE} "${PROJECT_SOURCE_DIR}/tests/python/run_pytest.py" "${t}"
             WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
    set_tests_properties(python_${name} PROPERTIES SKIP_RETURN_CODE 77
      ENVIRONMENT "${python_test_env}")
  endforeach()
  # `pip install .` into a fresh venv, then import tclvm from outside the checkout
  # (tests/python/install). It builds the library again through scikit-build-core: seconds
  # when this tree is built through ccache (then it runs by default), a full build without
  # it (then only when asked: TCLVM_PIP_INSTALL_TEST=1 ctest -L install).
  # In a sanitized build the wheel would still be built without the sanitizers (pyproject.toml
  # configures a Release build), so the test would check nothing they see, at the cost of a
  # second build of the library: skipped there, saying so.
  if(TCLVM_SANITIZE)
    add_test(NAME python_pip_install COMMAND ${CMAKE_COMMAND} -E echo
             "TCLVM_TEST_SKIPPED: pip install . builds an uninstrumented Release wheel; run it in a normal build")
    set_tests_properties(python_pip_install PROPERTIES SKIP_REGULAR_EXPRESSION "TCLVM_TEST_SKIPPED")
  else()
    add_test(NAME python_pip_install
             COMMAND bash "${PROJECT_SOURCE_DIR}/tests/python/install/pip_install.sh" "${PROJECT_SOURCE_DIR}"
                     "${PROJECT_BINARY_DIR}" "${Python3_EXECUTABLE}")
  endif()
  set_tests_properties(python_pip_install PROPERTIES LABELS install SKIP_RETURN_CODE 77 TIMEOUT 3600)
endif()
