# One static library per module (lib/<module>/), so a module builds and tests on its own.
# Dependencies point down the design's picture only: mocap -> data; compute -> covariance
# -> likelihood/priors/constraints -> model -> optimise -> infer.
function(tclvm_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;EXTRA_SOURCES;EXCLUDE" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp")
  foreach(excluded IN LISTS ARG_EXCLUDE)
    list(REMOVE_ITEM srcs "${CMAKE_CURRENT_SOURCE_DIR}/${excluded}")
  endforeach()
  if(NOT srcs AND NOT ARG_EXTRA_SOURCES)
    # Headers only (so far): an interface library keeps the dependency graph valid.
    add_library(tclvm_${name} INTERFACE)
    target_include_directories(tclvm_${name} INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
    target_link_libraries(tclvm_${name} INTERFACE Eigen3::Eigen ${ARG_DEPS})
    set_property(GLOBAL APPEND PROPERTY TCLVM_MODULES tclvm_${name})
    return()
  endif()
  add_library(tclvm_${name} STATIC ${srcs} ${ARG_EXTRA_SOURCES})
  target_include_directories(tclvm_${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(tclvm_${name} PUBLIC Eigen3::Eigen ${ARG_DEPS})
  set_property(GLOBAL APPEND PROPERTY TCLVM_MODULES tclvm_${name})
endfunction()

set(generated_kernels "${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_kernels.cpp")
tclvm_embed_kernels("${generated_kernels}")

tclvm_module(util)
tclvm_module(mocap DEPS tclvm_util)
tclvm_module(synth DEPS tclvm_mocap)
tclvm_module(data DEPS tclvm_mocap tclvm_synth)
tclvm_module(compute DEPS tclvm_util OpenCL::OpenCL clblast EXTRA_SOURCES "${generated_kernels}")
tclvm_module(covariance DEPS tclvm_compute)
tclvm_module(likelihood DEPS tclvm_covariance)
# lib/priors/ holds every prior on X, so that browsing finds eq. 3 beside eqs. 4-5. The LLE
# prior is plain math (module tclvm_priors); the Gaussian and GPDM priors are objective
# terms built on model/gp_mapping, so they compile into tclvm_model (below), which keeps
# the dependencies pointing one way.
set(prior_terms priors/gaussian_prior.cpp priors/gpdm_prior.cpp)
tclvm_module(priors DEPS tclvm_covariance EXCLUDE ${prior_terms})
tclvm_module(constraints DEPS tclvm_covariance)
# model -> mocap: a model file keeps the BVH hierarchy its rows come from (mocap/bvh_pose.h).
tclvm_module(model DEPS tclvm_likelihood tclvm_priors tclvm_constraints tclvm_mocap EXTRA_SOURCES ${prior_terms})
tclvm_module(optimise DEPS tclvm_model tclvm_data NLopt::nlopt_cxx)
tclvm_module(infer DEPS tclvm_model tclvm_optimise)

# Model files record the version that wrote them.
set_source_files_properties(model/latent_variable_model.cpp PROPERTIES COMPILE_DEFINITIONS
  "TCLVM_VERSION=\"${PROJECT_VERSION}\"")

# Everything, for the command and the experiment drivers.
get_property(modules GLOBAL PROPERTY TCLVM_MODULES)
add_library(tclvm_all INTERFACE)
target_link_libraries(tclvm_all INTERFACE ${modules})

# Training split across MPI ranks: not in tclvm_all, so that only what trains over MPI
# (the tclvm command, tests/mpi) links MPI, and the Python module does not.
if(TCLVM_MPI)
  tclvm_module(parallel DEPS tclvm_model tclvm_data MPI::MPI_CXX)
  target_compile_definitions(tclvm_parallel PUBLIC TCLVM_HAVE_MPI=1)
endif()
