# Tests of include/dpb/io: save and load of every learner.
dpb_add_test(dpb_io_tests SOURCES learner_state_test.cpp bad_input_test.cpp strong_guarantee_test.cpp LABELS io)

add_executable(state_roundtrip state_roundtrip.cpp)
target_link_libraries(state_roundtrip PRIVATE dpb::dpb dpb_warnings)
foreach(learner dpb greedy medoid dpp information max_regret random)
  add_test(NAME "state_roundtrip:${learner}"
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:state_roundtrip> -DLEARNER=${learner}
                   -DDIR=${CMAKE_CURRENT_BINARY_DIR}/roundtrip -P ${CMAKE_CURRENT_SOURCE_DIR}/state_roundtrip.cmake)
  set_tests_properties("state_roundtrip:${learner}" PROPERTIES LABELS io)
endforeach()

# Tests of include/dpb/io/trajectory_features.hpp: a user's trajectory set from CSV and .npy.
dpb_add_test(trajectory_features_test SOURCES trajectory_features_test.cpp LABELS io)

# Tests of include/dpb/io/pool_file.hpp: pools from .csv, .npy and .npz files (libzip).
if(TARGET dpb::pool_files)
  dpb_add_test(pool_file_test SOURCES pool_file_test.cpp LIBRARIES dpb::pool_files LABELS io)
endif()
