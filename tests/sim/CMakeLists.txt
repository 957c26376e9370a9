# Tests of include/dpb/sim and include/dpb/stats (see tests/CMakeLists.txt for dpb_add_test).
dpb_add_test(sim_test
  SOURCES t_test_test.cpp scenario_test.cpp metrics_test.cpp experiment_test.cpp sweep_test.cpp results_test.cpp
  LABELS sim)

# The reproduction program end to end on Driver (examples/reproduce.cpp, --quick).
if(DPB_BUILD_EXAMPLES AND NOT DPB_SANITIZE)
  add_test(NAME sim_reproduce_quick
           COMMAND ${CMAKE_COMMAND} -DREPRODUCE=$<TARGET_FILE:reproduce>
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/reproduce_smoke -P ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_smoke.cmake)
  set_tests_properties(sim_reproduce_quick PROPERTIES LABELS sim)
endif()

# The reproduction's official profile (the published code's behaviours) and one flag against it.
if(DPB_BUILD_EXAMPLES AND NOT DPB_SANITIZE)
  add_test(NAME sim_reproduce_profile
           COMMAND ${CMAKE_COMMAND} -DREPRODUCE=$<TARGET_FILE:reproduce>
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/reproduce_profile -P ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_profile.cmake)
  set_tests_properties(sim_reproduce_profile PROPERTIES LABELS sim)
  # DPB's radius (--radius theorem1|design|constant).
  add_test(NAME sim_reproduce_radius
           COMMAND ${CMAKE_COMMAND} -DREPRODUCE=$<TARGET_FILE:reproduce>
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/reproduce_radius -P ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_radius.cmake)
  set_tests_properties(sim_reproduce_radius PROPERTIES LABELS sim)
endif()

# The reproduction on a trajectory set from a file (--pool-file), in the published .npz layout.
if(DPB_BUILD_EXAMPLES AND NOT DPB_SANITIZE AND TARGET dpb::pool_files)
  add_test(NAME sim_reproduce_pool_file
           COMMAND ${CMAKE_COMMAND} -DREPRODUCE=$<TARGET_FILE:reproduce> -DPYTHON=/usr/bin/python3
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/reproduce_pool_file -P ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_pool_file.cmake)
  set_tests_properties(sim_reproduce_pool_file PROPERTIES LABELS sim)
endif()

# The reproduction with Avoiding's arm in the wine-glass scene: the set, the report and the default
# results directory name them.
if(DPB_BUILD_EXAMPLES AND NOT DPB_SANITIZE AND TARGET dpb::avoiding)
  add_test(NAME sim_reproduce_arm
           COMMAND ${CMAKE_COMMAND} -DREPRODUCE=$<TARGET_FILE:reproduce>
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/reproduce_arm -P ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_arm.cmake)
  set_tests_properties(sim_reproduce_arm PROPERTIES LABELS sim)
endif()

# Sweep files (examples/sweeps/, docs/sweeps.md): locally with threads, shards and resumption byte
# for byte; the refused files and their messages; and on a real one-node Slurm (docs/cluster.md),
# which fails when no cluster can be started unless DPB_SKIP_SLURM=1.
if(DPB_BUILD_EXAMPLES AND NOT DPB_SANITIZE)
  add_test(NAME sim_sweep_local
           COMMAND ${CMAKE_COMMAND} -DREPRODUCE=$<TARGET_FILE:reproduce>
                   -DSWEEP=${PROJECT_SOURCE_DIR}/examples/sweeps/quick-gamma-alpha.json
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sweep_local -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_local.cmake)
  add_test(NAME sim_sweep_errors
           COMMAND ${CMAKE_COMMAND} -DREPRODUCE=$<TARGET_FILE:reproduce>
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sweep_errors -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_errors.cmake)
  add_test(NAME sim_slurm
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:reproduce>
                   ${PROJECT_SOURCE_DIR}/examples/sweeps/quick-gamma-alpha.json ${CMAKE_CURRENT_BINARY_DIR}/slurm)
  set_tests_properties(sim_sweep_local sim_sweep_errors PROPERTIES LABELS sim)
  set_tests_properties(sim_slurm PROPERTIES LABELS "sim;slurm" SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
