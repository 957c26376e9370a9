# libFuzzer targets (clang only: configure with -DDPB_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++;
# scripts/fuzz does it). Each target has a committed seed corpus in corpus/<target>/.
set(DPB_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
function(dpb_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dpb::dpb dpb_warnings)
  target_compile_options(${name} PRIVATE ${DPB_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${DPB_FUZZ_FLAGS})
endfunction()

dpb_add_fuzzer(learner_state_fuzz learner_state_fuzz.cpp)
dpb_add_fuzzer(pool_cache_fuzz pool_cache_fuzz.cpp)
dpb_add_fuzzer(sweep_cell_fuzz sweep_cell_fuzz.cpp)
