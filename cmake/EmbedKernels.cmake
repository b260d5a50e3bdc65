# Embeds every kernels/*.cl file into a generated C++ source, so an installed binary
# runs from any folder. Each file becomes an entry of tclvm::embedded_kernel_sources().
include("${CMAKE_CURRENT_LIST_DIR}/EmbedFiles.cmake")
function(tclvm_embed_kernels out_cpp)
  tclvm_embed_files(OUT "${out_cpp}" GLOB "${PROJECT_SOURCE_DIR}/kernels/*.cl"
                    HEADER "compute/embedded_kernels.h" FUNCTION embedded_kernel_sources)
endfunction()
