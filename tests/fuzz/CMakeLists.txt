# libFuzzer harnesses (TCLVM_FUZZ=ON, clang only): fuzz_asf, fuzz_amc, fuzz_bvh, fuzz_model,
# and fuzz_make_seeds, which writes their seed corpora from the generated gait.
# tests/fuzz/run.sh builds and runs them. Each links only the libraries it reads with.
set(fuzz_libs_asf tclvm_mocap)
set(fuzz_libs_bvh tclvm_mocap)
set(fuzz_libs_amc tclvm_synth)
set(fuzz_libs_model tclvm_model)
foreach(target asf amc bvh model)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE ${fuzz_libs_${target}})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE tclvm_model tclvm_synth)
